#pragma once
// The internal length's second kernel sum (cases/materials/README.md "Internal length"): a
// state variable averaged over a disc of radius R, independent of the smoothing length,
//   value_bar_i = sum_j w_ij V_j value_j / sum_j w_ij V_j,   w_ij = (1 - r_ij^2/R^2)^2 for r_ij < R,
// over i itself (w = 1) and the neighbours j of its row (neighbors::build_within), V_j = m_j/rho_j.
// Normalised by the weights' own sum, so that a free surface or an interface truncates the disc
// without biasing the average (Bazant & Jirasek 2002, J. Eng. Mech. 128:1119). For a smooth field
// in the plane, value_bar - value = (R^2/16) laplacian(value) + O(R^4) in the continuum limit
// (the bell weight's second moment <r^2> = R^2/4; <r^2>/(2 dim)).
#include <Eigen/Cholesky>
#include <cstdint>
#include <span>
#include <vector>

#include "gransph/particles/particle_set.hpp"

namespace gransph::sph {

/// value_bar_i as above; `value` has an entry per particle, ghosts included.
inline double bell_average(const particles::ParticleSet& p, Index i, std::span<const std::int32_t> row, double R,
                           const std::vector<double>& value) {
  const double inv_r2 = 1.0 / (R * R);
  const Vec xi = p.x[i];
  double sw = p.m[i] / p.rho[i], sv = sw * value[i];
  for (const std::int32_t j : row) {
    const double q = 1.0 - (p.x[j] - xi).squaredNorm() * inv_r2;
    if (!(q > 0)) continue;
    const double w = q * q * p.m[j] / p.rho[j];
    sw += w;
    sv += w * value[j];
  }
  return sv / sw;
}

/// The laplacian of `value` at i: a weighted least-squares fit of a quadratic to the differences
/// value_j - value_i over the disc of radius R, with the same bell weight w_ij V_j,
///   value_j - value_i ~ g . r_ji + (1/2) r_ji^T H r_ji,     laplacian_i = tr H,
/// r_ji = x_j - x_i (the unknowns g and H, dim + dim(dim+1)/2 of them, from their normal
/// equations in r/R). Exact for a quadratic field wherever the fit is determined, a truncated
/// disc at a free surface or an interface included: a one-sided moment estimate (the
/// differences' weighted mean over <r^2>) would read a gradient there as a laplacian of order
/// |grad| / R, which grows without bound as the spacing, and R with it, falls. In a lattice's
/// interior it tends to -k^2 for a plane wave as kR -> 0, with an error of order (kR)^2 (unit
/// tests). 0 where the neighbours do not determine the fit (fewer than its unknowns, or on a
/// line). The gradient form of the internal length evaluates it at the SPH kernel's support
/// (cases/materials/README.md "Internal length").
inline double bell_laplacian(const particles::ParticleSet& p, Index i, std::span<const std::int32_t> row, double R,
                             const std::vector<double>& value) {
  constexpr int dim = Vec::RowsAtCompileTime, nb = dim + dim * (dim + 1) / 2;
  using Basis = Eigen::Matrix<double, nb, 1>;
  const double inv_r = 1.0 / R;
  const Vec xi = p.x[i];
  const double vi = value[i];
  Eigen::Matrix<double, nb, nb> A = Eigen::Matrix<double, nb, nb>::Zero();
  Basis rhs = Basis::Zero();
  int used = 0;
  for (const std::int32_t j : row) {
    const Vec s = (p.x[j] - xi) * inv_r;
    const double q = 1.0 - s.squaredNorm();
    if (!(q > 0)) continue;
    const double w = q * q * p.m[j] / p.rho[j];
    // phi(s) = (s_a; s_a^2 / 2; s_a s_b for a < b)
    Basis phi;
    int k = 0;
    for (int a = 0; a < dim; ++a) phi[k++] = s[a];
    for (int a = 0; a < dim; ++a) phi[k++] = 0.5 * s[a] * s[a];
    for (int a = 0; a < dim; ++a)
      for (int b = a + 1; b < dim; ++b) phi[k++] = s[a] * s[b];
    A.template selfadjointView<Eigen::Lower>().rankUpdate(phi, w);
    rhs += (w * (value[j] - vi)) * phi;
    ++used;
  }
  if (used < nb) return 0.0;
  // A is symmetric positive semi-definite; a pivot of D far below the largest is a fit the
  // neighbours do not determine (all of them on a line, say).
  const Eigen::LDLT<Eigen::Matrix<double, nb, nb>, Eigen::Lower> ldlt(A);
  const Basis d = ldlt.vectorD();
  if (ldlt.info() != Eigen::Success || !(d.minCoeff() > 1e-10 * d.maxCoeff())) return 0.0;
  const Basis c = ldlt.solve(rhs);
  double trace = 0.0;  // the s_a^2 / 2 coefficients are R^2 H_aa
  for (int a = 0; a < dim; ++a) trace += c[dim + a];
  return trace * inv_r * inv_r;
}

}  // namespace gransph::sph
