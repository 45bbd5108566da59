#pragma once
// Vector and tensor aliases. The spatial dimension lives here and in the kernels' normalisation
// only: a 3D build changes `dim` and adds the 3D kernel constants, the physics is written on Vec.
#include <Eigen/Core>
#include <cstdint>

namespace gransph {

/// Spatial dimension of the particle positions (2 = plane strain).
inline constexpr int dim = 2;

using Vec = Eigen::Matrix<double, dim, 1>;     ///< position, velocity, acceleration (m, m/s, m/s^2)
using MatD = Eigen::Matrix<double, dim, dim>;  ///< in-plane tensor (velocity gradient, B matrix)
using Vec3 = Eigen::Vector3d;
/// Full 3x3 tensor. Stresses are stored as a symmetric Mat3 (plane strain keeps sigma_zz);
/// tension positive, Pa.
using Mat3 = Eigen::Matrix3d;
using Index = std::int64_t;

/// Embed an in-plane tensor in 3x3 (zero out-of-plane row and column: plane strain kinematics).
inline Mat3 embed(const MatD& a) {
  Mat3 m = Mat3::Zero();
  m.topLeftCorner<dim, dim>() = a;
  return m;
}

/// Embed an in-plane rotation in 3x3 (the out-of-plane axis is kept: R_zz = 1).
inline Mat3 embed_rotation(const MatD& q) {
  Mat3 m = embed(q);
  m(2, 2) = 1.0;
  return m;
}

}  // namespace gransph
