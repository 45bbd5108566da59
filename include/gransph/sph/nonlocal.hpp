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
