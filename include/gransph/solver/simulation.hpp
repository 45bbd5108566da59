#pragma once
// The Simulation owns the particles, materials and boundaries of a case and advances them with
// a second-order explicit scheme (velocity Verlet / central difference):
//   v^{n+1/2} = v^n + dt/2 a^n
//   x^{n+1/2} = x^n + dt/2 (v^{n+1/2} + xsph^n),  x^{n+1} = x^n + dt (v^{n+1/2} + xsph^n)
//   kinematics pass at (x^{n+1/2}, v^{n+1/2}): drho, L, G
//   sigma^{n+1} = law.update(sigma^n, D, W, dt)  (the material-point contract; one call a step)
//   rho^{n+1} = rho^n + dt drho
//   force pass at (x^{n+1}, sigma^{n+1}, v^{n+1/2}): a^{n+1}, xsph^{n+1}, heat (viscosity, artificial stress)
//   e^{n+1} = e^n + dt [ (A^n + A^{n+1})/2 : G + heat ],  A = sigma/rho^2
//   v^{n+1} = v^{n+1/2} + dt/2 a^{n+1}
// Impedance faces (boundary/impedance.hpp) add their force to a, taken implicitly in v^{n+1} in
// the closing kick (a dashpot: no time-step limit); their work is summed kick by kick from the
// force and the kick's mean velocity, which is exactly the kinetic energy the kicks give.
// The energy equation pairs exactly with the momentum sum (same gradient, A_i : G_i), so the
// total kinetic + internal energy is conserved up to the time-integration error.
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "gransph/analysis/energy.hpp"
#include "gransph/boundary/impedance.hpp"
#include "gransph/boundary/pressure_load.hpp"
#include "gransph/io/binary.hpp"
#include "gransph/io/case_file.hpp"
#include "gransph/neighbors/neighbor_list.hpp"
#include "gransph/particles/geometry.hpp"
#include "gransph/particles/particle_set.hpp"
#include "gransph/sph/passes.hpp"

namespace gransph::solver {

/// The lattice points of a body of a case: its shape filled at its spacing, within the sector's
/// wedge when the case has rotational periodicity (an annulus becomes the annular sector).
std::vector<particles::LatticePoint> body_points(const io::Case& c, const io::BodySpec& spec);

class Simulation {
 public:
  /// Build the particles, neighbours, faces and loads of the case (which the Simulation keeps,
  /// unchanged, as its configuration). Throws InputError for a case that cannot be set up.
  explicit Simulation(io::Case c);

  /// Advance one step; returns the step used. Throws NumericalError on a non-finite value or a
  /// collapsed time step, naming step, time, particle, body and field.
  double step();

  double time() const { return t_; }
  /// The case's end: its end_time reached (to 1e-12 of it) or its max_steps taken.
  bool finished() const {
    const auto& s = case_.simulation;
    return !(t_ < s.end_time * (1.0 - 1e-12)) || (s.max_steps >= 0 && step_ >= s.max_steps);
  }
  long steps() const { return step_; }
  long rebuilds() const { return rebuilds_; }
  /// Wall time spent in the material laws' updates so far, s.
  double material_seconds() const { return material_seconds_; }
  /// Wall time in the nonlocal averages of the internal length (nonlocal.cpp), s.
  double nonlocal_seconds() const { return nonlocal_seconds_; }
  const io::Case& config() const { return case_; }
  const particles::ParticleSet& particles() const { return p_; }
  particles::ParticleSet& particles() { return p_; }
  const std::vector<materials::Material>& materials() const { return case_.materials; }
  const neighbors::NeighborList& neighbors() const { return nl_; }
  const sph::KinematicRates& kinematics() const { return kin_; }

  analysis::Energies energies() const;
  /// Work done on the bodies through the impedance faces and pressure loads since the start, J
  /// (per unit depth).
  double boundary_work() const { return boundary_work_; }
  /// Net work of the contact forces on all bodies since the start, J (minus the energy the
  /// contact springs hold and friction dissipated).
  double contact_work() const { return contact_work_; }
  /// Smallest distance between particles of different groups in contact over the run, in units
  /// of their mean spacing (infinity if none came within a spacing).
  double closest_contact() const { return closest_contact_; }
  /// The particles a pressure load acts on.
  const std::vector<Index>& load_particles(std::size_t k) const { return loads_.particles(k); }
  /// Angular momentum about the sector's axis (the origin without a sector), kg m^2/s per m.
  Spin angular_momentum() const;
  /// Particles wrapped across a periodic or sector face since this Simulation was built (or
  /// restored): a diagnostic, not part of the checkpoint.
  long face_crossings() const { return face_crossings_; }

  /// The worst the case's [guards] have seen so far, as fractions of their scales: the largest
  /// particle speed over (c_ref + v_ref), the lowest specific internal energy over c_ref^2, the
  /// largest energy-balance error over its scale (io::GuardSettings). Reported in summary.json.
  struct Plausibility {
    double speed = 0.0, energy = HUGE_VAL, energy_balance = 0.0;
  };
  const Plausibility& plausibility() const { return plausibility_; }
  /// Whether the energy balance closes (no rigid body shares an SPH group with a deformable
  /// one, whose forces on it no account counts): the energy guard runs only then.
  bool energy_balance_closed() const { return balance_closed_; }

  /// The mean over a face's particles (area-weighted) of the traction on the body and the
  /// velocity, at the current time; in the face frame: normal_stress = -t.n (compression
  /// positive), shear_stress = -t.tangent (the body's traction on the half-space along tangent),
  /// normal_velocity = v.n (outward), shear_velocity = v.tangent.
  using FaceReading = boundary::ImpedanceFaces::Reading;
  FaceReading face_reading(std::size_t face) const { return faces_.reading(face, p_); }
  std::size_t face_particle_count(std::size_t face) const { return faces_.particle_count(face); }
  /// Fill the laws' output-only state fields (materials/outputs.hpp) at the current state; the
  /// step does not keep them current. Frame writers call this first.
  void derive_outputs();
  /// The time step the next call to step() will use.
  double next_dt() const;

  /// Everything the run needs to continue bit for bit (cases/README.md "Reliability", "Checkpoint and restart"): the
  /// real particles, every body's material state, the neighbour list's reference positions,
  /// the rates carried from one step to the next (XSPH, viscous signal speed, load, contact and
  /// face forces), the surface sets, the energy accounts and counters. Not the wall times.
  void save(io::BinaryWriter& w) const;
  /// Continue from save()'s bytes. The simulation must have been built from the same case: the
  /// particle and body counts are checked. The neighbour list is rebuilt at the saved reference
  /// positions, so it, its ghosts and its pair order are the ones the saved run had.
  void restore(io::BinaryReader& r);

 private:
  /// The bodies' particles, their laws' state blocks and their initial motion and prestress;
  /// refuses bodies outside a periodic box or overlapping (setup.cpp).
  void build_particles();
  void rebuild_neighbors();  ///< wrap_into_cell, then build_neighbors
  void wrap_into_cell();     ///< real particles that left the sector or periodic box moved back in
  void build_neighbors();    ///< ghosts, the neighbour list, x_ref_ and prepare() at the positions as they are
  bool needs_rebuild(double dt) const;
  /// A, R, c (and the contact's modulus and spacing) for all particles, ghosts included, and the
  /// real particles' wave_speed_. With `with_law_terms` false the real particles' law terms are
  /// taken as update_materials left them (the step: the state they come from was built there,
  /// once).
  void prepare(bool with_law_terms = true);
  /// c, modulus, spacing and wave_speed_ of real particle i from its law and state, at density rho.
  template <class Law>
  void law_terms(const Law& law, const typename Law::State& st, Index i, double rho);
  /// The laws' step for every real particle and, from the same state, the law terms of prepare()
  /// at the end-of-step density rho + dt drho (the step's continuity update, computed alike).
  void update_materials(double dt);
  /// The internal length (nonlocal.cpp): each nonlocal law's variable averaged over its radius R
  /// with the weight (1 - r^2/R^2)^2 and the volumes m/rho, among the particles of the same SPH
  /// group whose laws have one, and the excess (value - average) written into the law's state.
  void nonlocal_averages();
  /// The radius of the nonlocal average of every particle's law (0: local), ghosts included,
  /// and the lists of nonlocal_averages (after the ghosts are made).
  void build_nonlocal();
  /// The bodies' density_perturbation (io::BodySpec): eta, rho and m of their particles.
  void perturb_density();
  /// The largest radius of the laws' nonlocal sums, m (0: none): R, or the kernel's support at
  /// the largest smoothing length h_max for the gradient form.
  double nonlocal_reach(double h_max) const;
  /// The SPH kernel's support in smoothing lengths (2 for the cubic spline and Wendland C2).
  double kernel_support() const;
  void set_rigid(double t, bool positions);
  /// Non-finite values and the per-particle guards (speed, negative energy); throws NumericalError.
  void check_finite();
  /// The energy guard: the deformable bodies' energy against the work done on them.
  void check_energy_balance();
  void set_plausibility_reference();
  /// The energy of the bodies that are not rigid, J/m (serial sums): kinetic, internal
  /// (sum m e) and sum m |e| (the balance's scale).
  struct DeformableEnergy {
    double kinetic = 0.0, internal = 0.0, abs_internal = 0.0;
    double total() const { return kinetic + internal; }
  };
  DeformableEnergy deformable_energy() const;
  /// "step n, t = ... s: particle i of body 'b' at (x, y) m": where a failure message starts.
  std::string particle_at(Index i) const;
  /// The surface, its pressure loads and the contact and load forces at the start.
  void build_loads();
  /// Contact and pressure-load forces at the current configuration and time t into
  /// contact_force_ and load_force_ (the normals of the last kinematics pass).
  void external_forces(double t);
  /// Work of the load and contact forces over a half kick that starts at velocity v with the
  /// acceleration p_.a (mean velocity v + dt/4 a).
  void kick_work(double dt, const std::vector<Vec>& v);

  const io::Case case_;
  sph::Settings sph_;  ///< the case's, with the surface normals the contact and loads need
  particles::ParticleSet p_;
  neighbors::NeighborList nl_;
  neighbors::NeighborList nonlocal_nl_;    ///< the internal length's lists (empty: no nonlocal law)
  std::vector<double> nonlocal_radius_;    ///< all particles: the radius of their sum, m (0: local)
  std::vector<double> nonlocal_gradient_;  ///< all particles: their law's gradient length l, m (0: not that form)
  std::vector<double> nonlocal_value_;     ///< scratch: the averaged variable of all particles
  sph::Prepared pre_;
  sph::KinematicRates kin_;
  sph::ForceRates force_;
  std::vector<Vec> x_ref_;  ///< positions at the last neighbour build
  std::vector<Vec> x_old_;  ///< start-of-step positions
  std::vector<Vec> x0_;     ///< initial positions (rigid bodies)
  std::vector<sph::SymD> A_old_;
  double t_ = 0.0;
  long step_ = 0;
  long rebuilds_ = 0;
  double skin_ = 0.0;
  double dt_floor_ = 0.0;  ///< the run stops if the step falls to this, s
  double material_seconds_ = 0.0;
  double nonlocal_seconds_ = 0.0;
  boundary::ImpedanceFaces faces_;
  double boundary_work_ = 0.0;
  boundary::PressureLoads loads_;
  std::vector<Vec> load_force_;     ///< per real particle: pressure-load force, N/m
  std::vector<Vec> contact_force_;  ///< per real particle: contact force, N/m
  std::vector<double> modulus_;     ///< all particles: the contact's P-wave modulus, Pa (Law::contact_modulus)
  std::vector<double> spacing_;     ///< all particles: the contact's spacing, the side of the cell m / rho_permanent, m
  /// Real particles: the longitudinal wave speed of the state and density, m/s, for next_dt; only
  /// for laws whose wave speed does not depend on the specific energy (next_dt computes the
  /// others': the energy changes after the material update).
  std::vector<double> wave_speed_;
  std::vector<Vec> v_half_;  ///< scratch: v^{n+1/2} of the reals
  double contact_work_ = 0.0;
  long face_crossings_ = 0;
  double c_ref_ = 0.0, v_ref_ = 0.0;  ///< largest initial wave speed and particle speed, m/s
  double energy0_ = 0.0;              ///< deformable_energy().total() at the start, J/m
  bool balance_closed_ = true;
  Plausibility plausibility_;
  double closest_contact_ = std::numeric_limits<double>::infinity();
};

}  // namespace gransph::solver
