#pragma once
// Incrementally objective stress rotation shared by all laws.
#include "gransph/core/types.hpp"

namespace gransph::materials {

/// Hughes & Winget (1980) rotation of the start-of-step stress by the mid-step spin W:
/// Q = (I - Om)^-1 (I + Om), Om = (dt/2) W, in the closed form Q = I + 2 (Om + Om^2)/(1 + |om|^2)
/// (om the axial vector of Om). Q is exactly orthogonal for skew W, so a rigid rotation leaves
/// every stress invariant unchanged to round-off (a forward-Euler Jaumann step would not).
inline Mat3 hughes_winget_rotation(const Mat3& W, double dt) {
  const Mat3 Om = 0.5 * dt * W;
  const double s = Om(2, 1) * Om(2, 1) + Om(0, 2) * Om(0, 2) + Om(1, 0) * Om(1, 0);
  return Mat3::Identity() + (2.0 / (1.0 + s)) * (Om + Om * Om);
}

inline Mat3 rotate_hughes_winget(const Mat3& stress, const Mat3& W, double dt) {
  const Mat3 Q = hughes_winget_rotation(W, dt);
  return Q * stress * Q.transpose();
}

}  // namespace gransph::materials
