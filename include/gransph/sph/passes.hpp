#pragma once
// The two neighbour passes of a step (gather form: each particle sums over its neighbours and
// writes only to itself, so the result does not depend on the thread count).
//
//  kinematics: at the mid-step configuration with the mid-step velocity: density rate
//    (continuity), the stress-power sum G_i that pairs exactly with the momentum equation, and
//    from it the velocity gradient with the kernel-gradient correction (Randles & Libersky 1996;
//    Bonet & Lok 1999) for the material update.
//  forces: at the end-of-step configuration with the end-of-step stress: acceleration from the
//    symmetric stress form, artificial viscosity and artificial stress, the heating by both
//    (their work, so that energy is conserved), and the XSPH correction.
#include <array>
#include <type_traits>
#include <vector>

#include "gransph/kernels/kernels.hpp"
#include "gransph/neighbors/neighbor_list.hpp"
#include "gransph/particles/particle_set.hpp"
#include "gransph/sph/terms.hpp"

namespace gransph::sph {

struct Settings {
  kernels::Kernel kernel = kernels::CubicSpline{};
  double h_over_dx = 1.5;
  ArtificialViscosity viscosity;
  double art_stress_epsilon = 0.0;  ///< 0 switches artificial stress off
  int art_stress_exponent = 4;
  double xsph_epsilon = 0.0;  ///< 0 switches XSPH off
  bool correct_gradient = true;
  /// Also compute the colour-gradient surface normals (set by the solver when contact or a
  /// pressure load needs them; not a case-file key).
  bool surface_normals = false;
  /// Also compute the viscosity's largest |mu_ij| per particle, ForceRates::mu_max (the
  /// adaptive step's limit; the solver clears it for a fixed step; not a case-file key).
  bool time_step_limit = true;
};

/// Per-particle factors prepared before a pass (sized to all particles, ghosts included).
struct Prepared {
  std::vector<SymD> A;    ///< sigma / rho^2 (in-plane)
  std::vector<SymD> R;    ///< artificial stress (zero when off)
  std::vector<double> c;  ///< bulk sound speed for viscosity, m/s
};

struct KinematicRates {
  std::vector<double> drho;  ///< density rate, kg/m^3/s
  std::vector<MatD> L;       ///< velocity gradient dv_a/dx_b, 1/s (corrected)
  std::vector<MatD> G;       ///< sum_j m_j (v_j - v_i) (x) grad_i W, kg/m^3/s (stress power with A_i)
  /// -sum_j (m_j/rho_j) grad_i W over the particle's own group, 1/m: the outward normal of a
  /// free surface or contact face (its length is about 1/(2h) there and near 0 inside).
  /// Filled only with Settings::surface_normals, for all particles (a ghost's is its source's,
  /// rotated with it).
  std::vector<Vec> normal;
  std::vector<double> pair_f;  ///< scratch: grad_i W = f (x_i - x_j) per unordered pair
  void resize(Index n);
};

/// The empty member of a PairTerm without that term (it takes no space; one type per member,
/// as two empty members of one type may not share an address).
template <int>
struct NoTerm {};

/// The force pass's terms of one unordered pair {i, j} (NeighborList::pair), computed once by
/// its owner row i < j and gathered by both rows; kept together so that the gather reads one
/// record per neighbour. Every term is either symmetric in i and j or antisymmetric, and an
/// antisymmetric one is exactly negated for row j: g_ji = -g_ij, and IEEE rounding is
/// sign-symmetric, so both rows sum what each would have computed for itself, bit for bit.
template <bool Mu, bool W>
struct PairTerm {
  static constexpr bool has_mu = Mu;  ///< the pass limits the step (Settings::time_step_limit)
  static constexpr bool has_w = W;    ///< the pass has XSPH
  /// [(A_i + A_j) + f^n (R_i + R_j)] g - Pi_ij g with g = grad_i W (antisymmetric): row i adds
  /// m_j F to its acceleration, row j subtracts m_i F; m/(s^2 kg).
  std::array<double, dim> F;
  /// Pi_ij v_ij . g - v_ij . f^n (R_i + R_j) g (symmetric), m^2/s^3 per kg/m^3: the heating by
  /// viscosity and artificial stress, which row i (and j) multiplies by m_j / 2 (m_i / 2).
  double heat;
  /// Viscosity mu_ij (<= 0) within the kernel support, 0 beyond it, m/s: only where the step
  /// is adaptive (Settings::time_step_limit).
  [[no_unique_address]] std::conditional_t<Mu, double, NoTerm<0>> mu;
  /// W / rho_bar, m/kg: only with XSPH.
  [[no_unique_address]] std::conditional_t<W, double, NoTerm<1>> w;
};
// What a pass neither needs nor computes, it does not store: 24 to 40 bytes a pair in 2D.
static_assert(sizeof(PairTerm<false, false>) == (dim + 1) * sizeof(double));
static_assert(sizeof(PairTerm<true, true>) == (dim + 3) * sizeof(double));

/// What the force pass gives besides the acceleration (which it writes into the particles' own
/// array).
struct ForceRates {
  std::vector<Vec> xsph;       ///< XSPH velocity correction, m/s
  std::vector<double> heat;    ///< specific heating by viscosity and artificial stress, W/kg
  std::vector<double> mu_max;  ///< largest |mu_ij| of the viscosity, m/s (time-step limit)
  // Scratch of the pass: the one of its kind (an adaptive step: mu; XSPH: w) in use.
  std::vector<PairTerm<true, false>> pairs_mu;
  std::vector<PairTerm<true, true>> pairs_mu_w;
  std::vector<PairTerm<false, false>> pairs_plain;
  std::vector<PairTerm<false, true>> pairs_w;
  void resize(Index n);
};

void kinematics_pass(const particles::ParticleSet& p, const neighbors::NeighborList& nl, const Settings& s,
                     KinematicRates& out);

/// The rates at the current configuration: `a` (sized to at least the real particles) gets each
/// real particle's acceleration, m/s^2; `out` the rest.
void force_pass(const particles::ParticleSet& p, const neighbors::NeighborList& nl, const Settings& s,
                const Prepared& pre, ForceRates& out, std::vector<Vec>& a);

}  // namespace gransph::sph
