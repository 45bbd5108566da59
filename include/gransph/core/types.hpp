#pragma once
// Vector and tensor aliases. The spatial dimension is `dim`: the SPH passes, the neighbour search,
// the laws (3x3 always) and the VTK writer are written on Vec / MatD of it. The pieces that are
// still 2D stop a 3D build with a static_assert that names them: the kernels' normalisation, the
// shapes and lattices, the rotational sector about z, the contact's surface chord, a body's spin
// about z, the artificial stress's principal frame and the band analysis.
#include <Eigen/Core>
#include <cstdint>
#include <ostream>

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

/// A position in messages: "(x, y)" (and ", z" in 3D), in the stream's format.
struct Point {
  const Vec& x;
};
inline std::ostream& operator<<(std::ostream& os, Point p) {
  os << '(' << p.x[0];
  for (int d = 1; d < dim; ++d) os << ", " << p.x[d];
  return os << ')';
}

}  // namespace gransph
