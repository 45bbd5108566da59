#pragma once
// Small tensor helpers shared by the SPH terms and the material laws.
#include "gransph/core/types.hpp"

namespace gransph {

/// Mean stress (1/3) tr(sigma); tension positive.
inline double mean_stress(const Mat3& s) { return s.trace() / 3.0; }

/// Pressure, compression positive: p = -tr(sigma)/3.
inline double pressure(const Mat3& s) { return -mean_stress(s); }

inline Mat3 deviator(const Mat3& s) { return s - mean_stress(s) * Mat3::Identity(); }

/// von Mises equivalent stress sqrt(3/2 S:S).
inline double von_mises(const Mat3& s) {
  const Mat3 d = deviator(s);
  return std::sqrt(1.5 * d.cwiseProduct(d).sum());
}

inline double ddot(const Mat3& a, const Mat3& b) { return a.cwiseProduct(b).sum(); }

}  // namespace gransph
