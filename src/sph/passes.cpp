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

/// grad_i W = f (x_i - x_j) for every unordered pair (the kinematics pass's symmetric term).
template <class K, bool UniformH>
void gradient_factors(const particles::ParticleSet& p, const neighbors::NeighborList& nl, std::vector<double>& f) {
  const Index n = p.n_real;
  const Vec* x = p.x.data();
  const double* h = p.h.data();
  const PairH<K, UniformH> ph(p.h);
  double* tf = f.data();
  parallel_for(n, [&](Index i) {
    const Vec xi = x[i];
    const double hi = h[i];
    Index id = nl.first_pair[i];
    for (Index k = nl.upper[i]; k < nl.offsets[i + 1]; ++k, ++id) {
      const std::int32_t j = nl.index[k];
      const double r = std::sqrt(std::max((xi - x[j]).squaredNorm(), kTiny));
      const double inv_h = ph.inv_h(hi, h[j]);
      tf[id] = ph.grad(inv_h) * K::dshape(r * inv_h) / r;  // (norm/h) f'(q)/r; zero beyond the support
    }
  });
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

// The force pass in two stages. Stage 1 computes, once per unordered pair, the terms symmetric
// in i and j: the kernel-gradient factor f (grad_i W = f r_ij), the artificial-stress factor f^n,
// XSPH's W/rho_bar, and the viscosity's Pi_ij and mu_ij. Stage 2 gathers them per particle with
// the terms that are not symmetric (stresses, velocities, masses). Both stages write only to
// their own rows, so the result does not depend on the thread count.
template <class K, bool UniformH>
void force_pair_terms(const particles::ParticleSet& p, const neighbors::NeighborList& nl, const Settings& s,
                      const Prepared& pre, std::vector<PairTerm>& t) {
  const Index n = p.n_real;
  const Vec* x = p.x.data();
  const Vec* v = p.v.data();
  const double* rho = p.rho.data();
  const double* h = p.h.data();
  const double* c = pre.c.data();
  const bool art = s.art_stress_epsilon > 0.0;
  // Artificial-stress factor f = W(r)/W(dp) = shape(r/h)/shape(1/h_over_dx), dp the spacing.
  const double inv_wdp = art ? 1.0 / K::shape(1.0 / s.h_over_dx) : 0.0;
  const int nexp = s.art_stress_exponent;
  const auto& visc = s.viscosity;
  const double eta2 = visc.eta2;
  const PairH<K, UniformH> ph(p.h);
  PairTerm* pt = t.data();

  parallel_for(n, [&](Index i) {
    const Vec xi = x[i], vi = v[i];
    const double hi = h[i], rhoi = rho[i], ci = c[i];
    Index id = nl.first_pair[i];
    for (Index k = nl.upper[i]; k < nl.offsets[i + 1]; ++k, ++id) {
      const std::int32_t j = nl.index[k];
      const Vec rij = xi - x[j];
      const double r2 = std::max(rij.squaredNorm(), kTiny);
      const double r = std::sqrt(r2);
      const double inv_h = ph.inv_h(hi, h[j]);
      const double hij = UniformH ? 1.0 / ph.inv_h0 : 0.5 * (hi + h[j]);
      const double q = r * inv_h;
      // One division serves 1/r, 1/(r^2 + eta2 h^2) (viscosity) and 1/rho_bar.
      const double den = r2 + eta2 * hij * hij;
      const double rho_sum = rhoi + rho[j];
      const double inv = 1.0 / (r * den * rho_sum);
      const double inv_rho_bar = 2.0 * r * den * inv;
      PairTerm& out = pt[id];
      out.f = ph.grad(inv_h) * K::dshape(q) * den * rho_sum * inv;
      out.fn = art ? pow_n(K::shape(q) * inv_wdp, nexp) : 0.0;
      out.w = inv_rho_bar * ph.w(inv_h) * K::shape(q);
      // Monaghan (1992) viscosity, 1/(r^2 + eta2 h^2) = r rho_sum inv.
      const double vr = (vi - v[j]).dot(rij);
      out.mu = visc.mu(vr, hij, r * rho_sum * inv);
      out.pi = visc.pi(out.mu, 0.5 * (ci + c[j]), inv_rho_bar);
    }
  });
}

void force_gather(const particles::ParticleSet& p, const neighbors::NeighborList& nl, const Settings& s,
                  const Prepared& pre, const std::vector<PairTerm>& t, ForceRates& out, std::vector<Vec>& a) {
  const Index n = p.n_real;
  const Vec* x = p.x.data();
  const Vec* v = p.v.data();
  const double* m = p.m.data();
  const SymD* A = pre.A.data();
  const SymD* R = pre.R.data();
  const bool art = s.art_stress_epsilon > 0.0;
  const bool xsph = s.xsph_epsilon > 0.0;
  const PairTerm* pt = t.data();

  parallel_for(n, [&](Index i) {
    const Vec xi = x[i], vi = v[i];
    const SymD Ai = A[i], Ri = R[i];
    Vec acc = Vec::Zero(), dv = Vec::Zero();
    double heat = 0, mu_min = 0;
    for (Index k = nl.offsets[i]; k < nl.offsets[i + 1]; ++k) {
      const std::int32_t j = nl.index[k];
      const PairTerm& tij = pt[nl.pair[k]];
      const Vec vij = vi - v[j];
      const Vec g = tij.f * (xi - x[j]);  // grad_i W
      // Momentum, symmetric stress form: dv_i/dt = sum m_j (sigma_i/rho_i^2 + sigma_j/rho_j^2) g.
      Vec f = (Ai + A[j]).dot(g);
      if (art) {
        // Gray, Monaghan & Swift (2001): + m_j f^n (R_i + R_j) g, its work counted as heat.
        const Vec fa = tij.fn * (Ri + R[j]).dot(g);
        f += fa;
        heat -= 0.5 * m[j] * vij.dot(fa);
      }
      // Viscosity: -m_j Pi g in momentum, (1/2) m_j Pi v.g as heat.
      f -= tij.pi * g;
      heat += 0.5 * m[j] * tij.pi * vij.dot(g);
      mu_min = std::min(mu_min, tij.mu);
      acc += m[j] * f;
      if (xsph) dv -= (m[j] * tij.w) * vij;  // XSPH (Monaghan 1989): -sum m_j / rho_bar W v_ij
    }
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
  dispatch(s, p, [&]<class K, bool U>() { gradient_factors<K, U>(p, nl, out.pair_f); });
  kinematics_gather(p, nl, s, out.pair_f, out);
  if (s.surface_normals)
    for (Index k = 0; k < p.n_ghost(); ++k)
      out.normal[p.n_real + k] = p.ghost_transform[k].Q * out.normal[p.ghost_source[k]];
}

void force_pass(const particles::ParticleSet& p, const neighbors::NeighborList& nl, const Settings& s,
                const Prepared& pre, ForceRates& out, std::vector<Vec>& a) {
  out.resize(p.n_real);
  out.pairs.resize(static_cast<std::size_t>(nl.n_unique_pairs()));
  dispatch(s, p, [&]<class K, bool U>() { force_pair_terms<K, U>(p, nl, s, pre, out.pairs); });
  force_gather(p, nl, s, pre, out.pairs, out, a);
}

}  // namespace gransph::sph
