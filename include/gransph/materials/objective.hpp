#pragma once
// Incrementally objective stress rotation shared by all laws.
#include <Eigen/LU>

#include "gransph/core/types.hpp"

namespace gransph::materials {

/// Hughes & Winget (1980) rotation of the start-of-step stress by the mid-step spin W:
/// Q = (I - dt/2 W)^-1 (I + dt/2 W) is exactly orthogonal for skew W, so a rigid rotation leaves
/// every stress invariant unchanged to round-off (a forward-Euler Jaumann step would not).
inline Mat3 rotate_hughes_winget(const Mat3& stress, const Mat3& W, double dt) {
  const Mat3 I = Mat3::Identity();
  const Mat3 Q = (I - 0.5 * dt * W).inverse() * (I + 0.5 * dt * W);
  return Q * stress * Q.transpose();
}

}  // namespace gransph::materials
