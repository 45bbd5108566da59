#pragma once
// The internal length's second kernel sum (cases/materials/README.md "Internal length"): a
// state variable averaged over a disc of radius R, independent of the smoothing length,
//   value_bar_i = sum_j w_ij V_j value_j / sum_j w_ij V_j,   w_ij = (1 - r_ij^2/R^2)^2 for r_ij < R,
// over i itself (w = 1) and the neighbours j of its row (neighbors::build_within), V_j = m_j/rho_j.
// Normalised by the weights' own sum, so that a free surface or an interface truncates the disc
// without biasing the average (Bazant & Jirasek 2002, J. Eng. Mech. 128:1119). For a smooth field
// in the plane, value_bar - value = (R^2/16) laplacian(value) + O(R^4) in the continuum limit
// (the bell weight's second moment <r^2> = R^2/4; <r^2>/(2 dim)).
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

}  // namespace gransph::sph

namespace gransph::sph {

/// The laplacian of `value` at i from the same bell weight over a disc of radius R, normalised by
/// the weights' own second moment:
///   lap_i = 2 dim sum_j w_ij V_j (value_j - value_i) / sum_j w_ij V_j r_ij^2.
/// Exact for a quadratic field wherever the neighbourhood's weighted second moments are isotropic
/// and its odd moments vanish (a lattice's interior); in the continuum its transfer of a plane wave
/// cos(k.x) is -16 (1 - W(kR)) / R^2 (the plane), which tends to -k^2 as kR -> 0. At a free surface
/// the odd moments no longer cancel and it carries a first-order error, as every one-sided
/// estimate does. The gradient form of the internal length evaluates it at the SPH kernel's
/// support (cases/materials/README.md "Internal length").
inline double bell_laplacian(const particles::ParticleSet& p, Index i, std::span<const std::int32_t> row, double R,
                             const std::vector<double>& value) {
  constexpr int dim = Vec::RowsAtCompileTime;
  const double inv_r2 = 1.0 / (R * R);
  const Vec xi = p.x[i];
  const double vi = value[i];
  double sm = 0.0, sv = 0.0;
  for (const std::int32_t j : row) {
    const double r2 = (p.x[j] - xi).squaredNorm();
    const double q = 1.0 - r2 * inv_r2;
    if (!(q > 0)) continue;
    const double w = q * q * p.m[j] / p.rho[j];
    sm += w * r2;
    sv += w * (value[j] - vi);
  }
  return sm > 0 ? 2.0 * dim * sv / sm : 0.0;
}

}  // namespace gransph::sph
