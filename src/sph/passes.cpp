#include "gransph/sph/passes.hpp"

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
  a.resize(s);
  xsph.resize(s);
  heat.resize(s);
  mu_max.resize(s);
}

namespace {

// Pairs at zero distance contribute nothing (both kernels have dW/dr = 0 at r = 0); the floor
// only keeps 0/0 out of the gradient.
constexpr double kTiny = 1e-300;

/// 1/h_ij for the pair, h_ij = (h_i + h_j)/2; a compile-time shortcut when all h are equal.
template <bool UniformH>
inline double inv_pair_h(double hi, double hj, double inv_h_uniform) {
  if constexpr (UniformH) return inv_h_uniform;
  else return 2.0 / (hi + hj);
}

/// grad_i W for the pair and the kernel argument q = r/h_ij (for W-dependent terms).
template <class K>
inline Vec kernel_gradient(const Vec& r, double r2, double inv_h, double& q) {
  const double inv_r = 1.0 / std::sqrt(r2);
  q = r2 * inv_r * inv_h;
  return (K::norm_inv(inv_h) * inv_h * K::dshape(q) * inv_r) * r;
}

bool uniform(const std::vector<double>& h) {
  return std::all_of(h.begin(), h.end(), [&](double x) { return x == h.front(); });
}

template <class K, bool UniformH>
void kinematics_impl(const particles::ParticleSet& p, const neighbors::NeighborList& nl,
                     const Settings& s, const Prepared& pre, KinematicRates& out) {
  const Index n = p.n_real;
  const Vec* x = p.x.data();
  const Vec* v = p.v.data();
  const double* m = p.m.data();
  const double* vol = pre.volume.data();
  const double* h = p.h.data();
  const bool correct = s.correct_gradient;
  const double inv_h0 = p.h.empty() ? 0.0 : 1.0 / p.h.front();

#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    const Vec xi = x[i], vi = v[i];
    const double hi = h[i];
    double drho = 0.0;
    MatD Lraw = MatD::Zero(), B = MatD::Zero(), G = MatD::Zero();
    for (const std::int32_t j : nl.of(i)) {
      const Vec r = xi - x[j];
      double q;
      const Vec g = kernel_gradient<K>(r, std::max(r.squaredNorm(), kTiny),
                                       inv_pair_h<UniformH>(hi, h[j], inv_h0), q);  // 0 beyond support
      const Vec vij = vi - v[j];
      const Vec mvij = m[j] * vij;
      drho += mvij.dot(g);  // continuity: drho_i/dt = sum m_j v_ij . g
      G.noalias() -= mvij * g.transpose();
      Lraw.noalias() -= (vol[j] * vij) * g.transpose();
      B.noalias() -= (vol[j] * r) * g.transpose();
    }
    MatD L = Lraw;
    if (correct) {
      // L = Lraw B^-1 reproduces any linear velocity field exactly (Randles & Libersky 1996);
      // B is near-singular only for a particle with too few neighbours, which keeps Lraw.
      const double det = B.determinant();
      if (std::abs(det) > 1e-3 * B.squaredNorm()) L = Lraw * B.inverse();
    }
    out.drho[i] = drho;
    out.L[i] = L;
    out.G[i] = G;
  }
}

template <class K, bool UniformH>
void force_impl(const particles::ParticleSet& p, const neighbors::NeighborList& nl,
                const Settings& s, const Prepared& pre, ForceRates& out) {
  const Index n = p.n_real;
  const Vec* x = p.x.data();
  const Vec* v = p.v.data();
  const double* m = p.m.data();
  const double* rho = p.rho.data();
  const double* h = p.h.data();
  const Sym2* A = pre.A.data();
  const Sym2* R = pre.R.data();
  const double* c = pre.c.data();
  const bool art = s.art_stress_epsilon > 0.0;
  const bool xsph = s.xsph_epsilon > 0.0;
  // Artificial-stress factor f = W(r)/W(dp) = shape(r/h)/shape(1/h_over_dx), dp the spacing.
  const double inv_wdp = art ? 1.0 / K::shape(1.0 / s.h_over_dx) : 0.0;
  const int nexp = s.art_stress_exponent;
  const auto& visc = s.viscosity;
  const double inv_h0 = p.h.empty() ? 0.0 : 1.0 / p.h.front();

#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    const Vec xi = x[i], vi = v[i];
    const double hi = h[i], rhoi = rho[i], ci = c[i];
    const Sym2 Ai = A[i], Ri = R[i];
    Vec acc = Vec::Zero(), dv = Vec::Zero();
    double heat = 0.0, mu_max = 0.0;
    for (const std::int32_t j : nl.of(i)) {
      const Vec r = xi - x[j];
      const double r2 = std::max(r.squaredNorm(), kTiny);
      const double inv_h = inv_pair_h<UniformH>(hi, h[j], inv_h0);
      double q;
      const Vec g = kernel_gradient<K>(r, r2, inv_h, q);
      const Vec vij = vi - v[j];
      const double mj = m[j];
      const double inv_rho_bar = 2.0 / (rhoi + rho[j]);
      // Momentum, symmetric stress form: dv_i/dt = sum m_j (sigma_i/rho_i^2 + sigma_j/rho_j^2) g.
      Vec f = (Ai + A[j]).dot(g);
      if (art) {
        // Gray, Monaghan & Swift (2001): + m_j f^n (R_i + R_j) g, and its work as heat.
        const Vec fr = ((Ri + R[j]).dot(g)) * pow_n(K::shape(q) * inv_wdp, nexp);
        f += fr;
        heat -= 0.5 * mj * vij.dot(fr);
      }
      const double mu = visc.mu(vij, r, r2, 1.0 / inv_h);
      const double pi = visc.pi(mu, 0.5 * (ci + c[j]), inv_rho_bar);
      f -= pi * g;
      heat += 0.5 * mj * pi * vij.dot(g);  // viscous heating, Monaghan (1992)
      mu_max = std::max(mu_max, -mu);
      acc += mj * f;
      if (xsph) dv -= (mj * inv_rho_bar * K::norm_inv(inv_h) * K::shape(q)) * vij;  // XSPH (Monaghan 1989)
    }
    out.a[i] = acc;
    out.xsph[i] = s.xsph_epsilon * dv;
    out.heat[i] = heat;
    out.mu_max[i] = mu_max;
  }
}

}  // namespace

void kinematics_pass(const particles::ParticleSet& p, const neighbors::NeighborList& nl,
                     const Settings& s, const Prepared& pre, KinematicRates& out) {
  out.resize(p.n_real);
  const bool u = uniform(p.h);
  std::visit([&](const auto& k) {
    using K = std::decay_t<decltype(k)>;
    u ? kinematics_impl<K, true>(p, nl, s, pre, out) : kinematics_impl<K, false>(p, nl, s, pre, out);
  }, s.kernel);
}

void force_pass(const particles::ParticleSet& p, const neighbors::NeighborList& nl,
                const Settings& s, const Prepared& pre, ForceRates& out) {
  out.resize(p.n_real);
  const bool u = uniform(p.h);
  std::visit([&](const auto& k) {
    using K = std::decay_t<decltype(k)>;
    u ? force_impl<K, true>(p, nl, s, pre, out) : force_impl<K, false>(p, nl, s, pre, out);
  }, s.kernel);
}

}  // namespace gransph::sph
