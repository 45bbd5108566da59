#include "gransph/sph/passes.hpp"

#include "gransph/core/parallel.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

namespace gransph::sph {

void KinematicRates::resize(Index n) {
  const auto s = static_cast<std::size_t>(n);
  drho.resize(s);
  L.resize(s);
  G.resize(s);
}

void ForceRates::resize(Index n) {
  const auto s = static_cast<std::size_t>(n);
  xsph.resize(s);
  heat.resize(s);
  mu_max.resize(s);
}

namespace {

// Pairs at zero distance contribute nothing (both kernels have dW/dr = 0 at r = 0); the floor
// only keeps 0/0 out of the gradient.
constexpr double kTiny = 1e-300;

/// The kernel-dependent constants of a pair: with uniform h they are computed once per pass.
template <class K, bool UniformH>
struct PairH {
  double inv_h0, grad0, w0;  // 1/h, norm(h)/h, norm(h) for the uniform case
  explicit PairH(const std::vector<double>& h)
      : inv_h0(h.empty() ? 0.0 : 1.0 / h.front()), grad0(K::norm_inv(inv_h0) * inv_h0), w0(K::norm_inv(inv_h0)) {}
  double inv_h(double hi, double hj) const {
    if constexpr (UniformH)
      return inv_h0;
    else
      return 2.0 / (hi + hj);
  }
  double grad(double inv_h) const {  // norm(h)/h
    if constexpr (UniformH)
      return grad0;
    else
      return K::norm_inv(inv_h) * inv_h;
  }
  double w(double inv_h) const {  // norm(h)
    if constexpr (UniformH)
      return w0;
    else
      return K::norm_inv(inv_h);
  }
};

bool uniform(const std::vector<double>& h) {
  return std::all_of(h.begin(), h.end(), [&](double x) { return x == h.front(); });
}

/// f.operator()<K, UniformH>() for the settings' kernel K and whether all smoothing lengths are
/// equal: the one place where the run-time choices become template parameters of the loops.
template <class F>
void dispatch(const Settings& s, const particles::ParticleSet& p, F&& f) {
  const bool u = uniform(p.h);
  std::visit(
      [&](const auto& k) {
        using K = std::decay_t<decltype(k)>;
        u ? f.template operator()<K, true>() : f.template operator()<K, false>();
      },
      s.kernel);
}

/// The pair loops take a row's pairs in batches of this size: the neighbours' data gathered
/// into arrays first, so that the arithmetic runs as a loop over plain arrays that the compiler
/// vectorises (square roots and divisions of several pairs at once).
constexpr int kBatch = 32;

/// grad_i W = f (x_i - x_j) for every unordered pair owned by the rows [b, e) (the kinematics
/// pass's symmetric term).
template <class K, bool UniformH>
void gradient_factor_rows(const particles::ParticleSet& p, const neighbors::NeighborList& nl, double* tf, Index b,
                          Index e) {
  const Vec* x = p.x.data();
  const double* h = p.h.data();
  const PairH<K, UniformH> ph(p.h);
  for (Index i = b; i < e; ++i) {
    const Vec xi = x[i];
    const double hi = h[i];
    const Index end = nl.offsets[i + 1];
    Index id = nl.first_pair[i];
    // In batches (kBatch): the neighbours' data gathered first, so that the arithmetic vectorises.
    for (Index k0 = nl.upper[i]; k0 < end; k0 += kBatch) {
      const int nb = static_cast<int>(std::min<Index>(kBatch, end - k0));
      alignas(64) double r2_[kBatch], h_[kBatch];
      for (int l = 0; l < nb; ++l) {
        const std::int32_t j = nl.index[k0 + l];
        r2_[l] = (xi - x[j]).squaredNorm();
        h_[l] = h[j];
      }
      double* out = tf + id;
      for (int l = 0; l < nb; ++l) {
        const double r = std::sqrt(std::max(r2_[l], kTiny));
        const double inv_h = ph.inv_h(hi, h_[l]);
        out[l] = ph.grad(inv_h) * K::dshape(r * inv_h) / r;  // (norm/h) f'(q)/r; zero beyond the support
      }
      id += nb;
    }
  }
}

void kinematics_gather(const particles::ParticleSet& p, const neighbors::NeighborList& nl, const Settings& s,
                       const std::vector<double>& f, KinematicRates& out) {
  const Index n = p.n_real;
  const Vec* x = p.x.data();
  const Vec* v = p.v.data();
  const double* m = p.m.data();
  const double* rho = p.rho.data();
  const double* tf = f.data();
  const bool correct = s.correct_gradient;
  const bool normals = s.surface_normals;

  parallel_for(n, [&](Index i) {
    const Vec xi = x[i], vi = v[i];
    // G = sum_j m_j (v_j - v_i) (x) g and Bm = sum_j m_j (x_j - x_i) (x) g (symmetric: g || r).
    MatD G = MatD::Zero();
    SymD Bm;
    Vec nrm = Vec::Zero();
    for (Index k = nl.offsets[i]; k < nl.offsets[i + 1]; ++k) {
      const std::int32_t j = nl.index[k];
      const Vec r = xi - x[j];
      const Vec g = (m[j] * tf[nl.pair[k]]) * r;  // m_j grad_i W
      const Vec vij = vi - v[j];
      for (int a = 0; a < dim; ++a)
        for (int b = 0; b < dim; ++b) G(a, b) -= vij[a] * g[b];
      for (int a = 0; a < dim; ++a)
        for (int b = a; b < dim; ++b) Bm(a, b) -= r[a] * g[b];
      if (normals) nrm -= g * (1.0 / rho[j]);
    }
    if (normals) out.normal[i] = nrm;
    const MatD B = Bm.full();
    // Continuity: drho_i/dt = sum_j m_j v_ij . g = -tr G.
    out.drho[i] = -G.trace();
    out.G[i] = G;
    // Corrected gradient L = G Bm^-1: exact for any linear velocity field (Randles & Libersky
    // 1996; the mass weights, like volume weights, cancel for a linear field). Uncorrected:
    // L = G / rho_i. Bm is near-singular only for a particle with too few neighbours.
    MatD L = G / p.rho[i];
    if (correct) {
      const double det = B.determinant();
      if (std::abs(det) > 1e-3 * B.squaredNorm()) L = G * B.inverse();
    }
    out.L[i] = L;
  });
}

// The force pass in two stages. Stage 1 computes, once per unordered pair, every term that is
// symmetric or antisymmetric in i and j: the stress, artificial-stress and viscous pair force F
// (without the masses), the heating Pi_ij v_ij . g - v_ij . (artificial-stress force), and where
// the pass needs them the viscosity's mu_ij (an adaptive step) and XSPH's W/rho_bar. Stage 2
// gathers them per particle with the masses, the sign of F and XSPH's velocities. Both stages
// write only to their own rows, so the result does not depend on the thread count, and it is bit
// for bit what one gather computing every term per neighbour gives (PairTerm).
template <class K, bool UniformH, class Term>
void force_pair_rows(const particles::ParticleSet& p, const neighbors::NeighborList& nl, const Settings& s,
                     const Prepared& pre, Term* pt, Index b, Index e) {
  constexpr bool xsph = Term::has_w, limit = Term::has_mu;
  constexpr int S = SymD::size;
  const Vec* x = p.x.data();
  const Vec* v = p.v.data();
  const double* rho = p.rho.data();
  const double* h = p.h.data();
  const double* c = pre.c.data();
  const SymD* A = pre.A.data();
  const SymD* R = pre.R.data();
  const bool art = s.art_stress_epsilon > 0.0;
  // Artificial-stress factor f = W(r)/W(dp) = shape(r/h)/shape(1/h_over_dx), dp the spacing.
  const double inv_wdp = art ? 1.0 / K::shape(1.0 / s.h_over_dx) : 0.0;
  const int nexp = s.art_stress_exponent;
  const auto& visc = s.viscosity;
  const double eta2 = visc.eta2;
  const PairH<K, UniformH> ph(p.h);

  for (Index i = b; i < e; ++i) {
    const Vec xi = x[i], vi = v[i];
    const double hi = h[i], rhoi = rho[i], ci = c[i];
    const SymD Ai = A[i], Ri = R[i];
    const Index end = nl.offsets[i + 1];
    Index id = nl.first_pair[i];
    for (Index k0 = nl.upper[i]; k0 < end; k0 += kBatch) {
      const int nb = static_cast<int>(std::min<Index>(kBatch, end - k0));
      // The pair's inputs: r_ij, v_ij, rho_j, c_j, h_j, A_i + A_j, R_i + R_j.
      alignas(64) double r_[dim][kBatch], v_[dim][kBatch], rho_[kBatch], c_[kBatch], h_[kBatch];
      alignas(64) double As[S][kBatch], Rs[S][kBatch];
      for (int l = 0; l < nb; ++l) {
        const std::int32_t j = nl.index[k0 + l];
        for (int d = 0; d < dim; ++d) {
          r_[d][l] = xi[d] - x[j][d];
          v_[d][l] = vi[d] - v[j][d];
        }
        rho_[l] = rho[j];
        c_[l] = c[j];
        h_[l] = h[j];
        for (int q = 0; q < S; ++q) As[q][l] = Ai.c[static_cast<std::size_t>(q)] + A[j].c[static_cast<std::size_t>(q)];
        if (art)
          for (int q = 0; q < S; ++q)
            Rs[q][l] = Ri.c[static_cast<std::size_t>(q)] + R[j].c[static_cast<std::size_t>(q)];
      }
      // The pair's terms, each written as the per-pair arithmetic in the same order of operations.
      // A loop without branches (Art a template parameter), so that it vectorises.
      alignas(64) double F_[dim][kBatch], heat_[kBatch], mu_[kBatch], w_[kBatch];
      const auto terms = [&]<bool Art>() {
        for (int l = 0; l < nb; ++l) {
          double r2 = r_[0][l] * r_[0][l], vr = v_[0][l] * r_[0][l];
          for (int d = 1; d < dim; ++d) {
            r2 += r_[d][l] * r_[d][l];
            vr += v_[d][l] * r_[d][l];
          }
          r2 = std::max(r2, kTiny);
          const double r = std::sqrt(r2);
          const double inv_h = ph.inv_h(hi, h_[l]);
          const double hij = UniformH ? 1.0 / ph.inv_h0 : 0.5 * (hi + h_[l]);
          const double q = r * inv_h;
          // One division serves 1/r, 1/(r^2 + eta2 h^2) (viscosity) and 1/rho_bar.
          const double den = r2 + eta2 * hij * hij;
          const double rho_sum = rhoi + rho_[l];
          const double inv = 1.0 / (r * den * rho_sum);
          const double inv_rho_bar = 2.0 * r * den * inv;
          const double f = ph.grad(inv_h) * K::dshape(q) * den * rho_sum * inv;
          double g[dim];  // grad_i W = f r_ij
          for (int d = 0; d < dim; ++d) g[d] = f * r_[d][l];
          if constexpr (xsph) w_[l] = inv_rho_bar * ph.w(inv_h) * K::shape(q);
          // Monaghan (1992) viscosity, 1/(r^2 + eta2 h^2) = r rho_sum inv.
          const double mu = visc.mu(vr, hij, r * rho_sum * inv);
          const double pi = visc.pi(mu, 0.5 * (ci + c_[l]), inv_rho_bar);
          // mu_max limits the time step (Monaghan 1992) over the neighbours in the kernel's support:
          // a listed pair beyond it (in the lists' skin) has no force and must not set dt, or the
          // step would depend on the skin, a cost setting. Pi g and Pi v.g vanish there anyway.
          if constexpr (limit) mu_[l] = q < K::support ? mu : 0.0;
          // Momentum, symmetric stress form: dv_i/dt = sum m_j (sigma_i/rho_i^2 + sigma_j/rho_j^2) g.
          double F[dim];
          for (int a = 0; a < dim; ++a) {
            F[a] = As[SymD::at(a, 0)][l] * g[0];
            for (int d = 1; d < dim; ++d) F[a] += As[SymD::at(a, d)][l] * g[d];
          }
          double va = 0.0;
          if constexpr (Art) {
            // Gray, Monaghan & Swift (2001): + m_j f^n (R_i + R_j) g, its work counted as heat.
            const double fn = pow_n(K::shape(q) * inv_wdp, nexp);
            double fa[dim];
            for (int a = 0; a < dim; ++a) {
              double Rg = Rs[SymD::at(a, 0)][l] * g[0];
              for (int d = 1; d < dim; ++d) Rg += Rs[SymD::at(a, d)][l] * g[d];
              fa[a] = fn * Rg;
              F[a] += fa[a];
            }
            va = v_[0][l] * fa[0];
            for (int d = 1; d < dim; ++d) va += v_[d][l] * fa[d];
          }
          // Viscosity: -m_j Pi g in momentum, (1/2) m_j Pi v.g as heat (and -(1/2) m_j va).
          double vg = v_[0][l] * g[0];
          for (int d = 1; d < dim; ++d) vg += v_[d][l] * g[d];
          heat_[l] = pi * vg - va;
          for (int a = 0; a < dim; ++a) F_[a][l] = F[a] - pi * g[a];
        }
      };
      art ? terms.template operator()<true>() : terms.template operator()<false>();
      for (int l = 0; l < nb; ++l, ++id) {
        Term& out = pt[id];
        for (int d = 0; d < dim; ++d) out.F[static_cast<std::size_t>(d)] = F_[d][l];
        out.heat = heat_[l];
        if constexpr (limit) out.mu = mu_[l];
        if constexpr (xsph) out.w = w_[l];
      }
    }
  }
}

template <class Term>
void force_gather(const particles::ParticleSet& p, const neighbors::NeighborList& nl, const Settings& s,
                  const std::vector<Term>& t, ForceRates& out, std::vector<Vec>& a) {
  constexpr bool xsph = Term::has_w, limit = Term::has_mu;
  const Index n = p.n_real;
  const Vec* v = p.v.data();
  const double* m = p.m.data();
  const Term* pt = t.data();

  parallel_for(n, [&](Index i) {
    const Vec vi = v[i];
    Vec acc = Vec::Zero(), dv = Vec::Zero();
    double heat = 0, mu_min = 0;
    // Entries below upper[i] have j < i: the pair's owner is j, so F is F_ji = -F_ij.
    const auto add = [&](Index k, bool owned) {
      const std::int32_t j = nl.index[k];
      const Term& tij = pt[nl.pair[k]];
      heat += 0.5 * m[j] * tij.heat;
      if constexpr (limit) mu_min = std::min(mu_min, tij.mu);
      const Vec F = Eigen::Map<const Vec>(tij.F.data());
      if (owned)
        acc += m[j] * F;
      else
        acc -= m[j] * F;
      if constexpr (xsph) dv -= (m[j] * tij.w) * (vi - v[j]);  // XSPH (Monaghan 1989): -sum m_j / rho_bar W v_ij
    };
    const Index up = nl.upper[i];
    for (Index k = nl.offsets[i]; k < up; ++k) add(k, false);
    for (Index k = up; k < nl.offsets[i + 1]; ++k) add(k, true);
    a[i] = acc;
    out.xsph[i] = s.xsph_epsilon * dv;
    out.heat[i] = heat;
    out.mu_max[i] = -mu_min;
  });
}

}  // namespace

void kinematics_pass(const particles::ParticleSet& p, const neighbors::NeighborList& nl, const Settings& s,
                     KinematicRates& out) {
  out.resize(p.n_real);
  out.pair_f.resize(static_cast<std::size_t>(nl.n_unique_pairs()));
  if (s.surface_normals) out.normal.resize(static_cast<std::size_t>(p.size()));
  dispatch(s, p, [&]<class K, bool U>() {
    parallel_blocks(p.n_real, [&](Index b, Index e) { gradient_factor_rows<K, U>(p, nl, out.pair_f.data(), b, e); });
  });
  kinematics_gather(p, nl, s, out.pair_f, out);
  if (s.surface_normals)
    for (Index k = 0; k < p.n_ghost(); ++k)
      out.normal[p.n_real + k] = p.ghost_transform[k].Q * out.normal[p.ghost_source[k]];
}

void force_pass(const particles::ParticleSet& p, const neighbors::NeighborList& nl, const Settings& s,
                const Prepared& pre, ForceRates& out, std::vector<Vec>& a) {
  out.resize(p.n_real);
  const auto run = [&]<class Term>(std::vector<Term>& pairs) {
    pairs.resize(static_cast<std::size_t>(nl.n_unique_pairs()));
    dispatch(s, p, [&]<class K, bool U>() {
      parallel_blocks(p.n_real, [&](Index b, Index e) { force_pair_rows<K, U>(p, nl, s, pre, pairs.data(), b, e); });
    });
    force_gather(p, nl, s, pairs, out, a);
  };
  const bool w = s.xsph_epsilon > 0.0;
  if (s.time_step_limit)
    w ? run(out.pairs_mu_w) : run(out.pairs_mu);
  else
    w ? run(out.pairs_w) : run(out.pairs_plain);
}

}  // namespace gransph::sph
