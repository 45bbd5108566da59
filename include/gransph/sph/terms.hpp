#pragma once
// The pairwise terms of updated-Lagrangian SPH for solids, each a small pure function. The
// passes (passes.hpp) sum them over neighbours in gather form. Convention: r = x_i - x_j,
// v = v_i - v_j, g = grad_i W(r, h_ij) with h_ij = (h_i + h_j)/2; stresses tension positive.
#include <algorithm>
#include <cmath>

#include "gransph/core/power.hpp"
#include "gransph/core/types.hpp"

namespace gransph::sph {

/// Symmetric in-plane tensor (xx, xy, yy): stress-like per-particle factors of the momentum sum.
struct Sym2 {
  double xx = 0, xy = 0, yy = 0;
  Vec dot(const Vec& g) const { return Vec(xx * g[0] + xy * g[1], xy * g[0] + yy * g[1]); }
  Sym2 operator+(const Sym2& o) const { return {xx + o.xx, xy + o.xy, yy + o.yy}; }
  Sym2 operator*(double s) const { return {xx * s, xy * s, yy * s}; }
  /// Double contraction with a full in-plane tensor.
  double ddot(const MatD& m) const { return xx * m(0, 0) + xy * (m(0, 1) + m(1, 0)) + yy * m(1, 1); }
  static Sym2 from(const Mat3& s) { return {s(0, 0), s(0, 1), s(1, 1)}; }
};

/// Monaghan (1992) artificial viscosity Pi_ij (Pa m^3/kg): Pi = (-alpha c mu + beta mu^2)/rho_bar
/// with mu = h min(v.r, 0) / (r^2 + eta2 h^2), so Pi = 0 for separating pairs (branch-free).
/// It enters the momentum sum as -m_j Pi g and the energy equation as (1/2) m_j Pi v.g.
/// The reciprocals are arguments: the force pass gets them from one division per pair.
struct ArtificialViscosity {
  double alpha = 1.0;
  double beta = 1.0;
  double eta2 = 0.01;
  /// mu_ij (<= 0), m/s, from v.r and 1/(r^2 + eta2 h^2).
  double mu(double v_dot_r, double h, double inv_den) const { return h * std::min(v_dot_r, 0.0) * inv_den; }
  double pi(double mu, double c_bar, double inv_rho_bar) const {
    return (-alpha * c_bar * mu + beta * mu * mu) * inv_rho_bar;
  }
};

/// Gray, Monaghan & Swift (2001) artificial stress of one particle: in the principal frame of the
/// in-plane stress, R_a = -epsilon sigma_a / rho^2 for each tensile principal stress sigma_a > 0,
/// zero otherwise; rotated back. In the momentum sum it enters as f^n (R_i + R_j),
/// f = W(r)/W(dp), dp the initial spacing.
inline Sym2 artificial_stress(const Sym2& s, double rho, double epsilon) {
  const double mean = 0.5 * (s.xx + s.yy);
  const double rad = std::hypot(0.5 * (s.xx - s.yy), s.xy);
  const double s1 = mean + rad, s2 = mean - rad;  // principal stresses, s1 >= s2
  const double k = -epsilon / (rho * rho);
  const double r1 = s1 > 0.0 ? k * s1 : 0.0;
  const double r2 = s2 > 0.0 ? k * s2 : 0.0;
  if (!(rad > 1e-12 * (std::abs(mean) + rad))) return {r1, 0.0, r1};  // isotropic: any frame
  // R = r1 P1 + r2 (I - P1) with the projector P1 = (S - s2 I)/(s1 - s2) onto the s1 direction.
  const double a = (r1 - r2) / (2.0 * rad);
  return {r2 + a * (s.xx - s2), a * s.xy, r2 + a * (s.yy - s2)};
}

}  // namespace gransph::sph
