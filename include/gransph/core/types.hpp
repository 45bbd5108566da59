#pragma once
// Vector and tensor aliases. The spatial dimension is `dim`, fixed when the sources are compiled
// (GRANSPH_DIM): the program `gransph` is 2D plane strain, `gransph3` the same sources in 3D.
// The SPH passes, the neighbour search, the boundaries, contact and the VTK writer are written on
// Vec / MatD of it; the laws are 3x3 always. A case file says which it is (`dimension`), and
// either program hands a case of the other dimension to the other (src/app/main.cpp).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <ostream>

namespace gransph {

#ifndef GRANSPH_DIM
#define GRANSPH_DIM 2
#endif
/// Spatial dimension of the particle positions: 2 (plane strain; the program `gransph`) or 3
/// (the program `gransph3`, built from the same sources with GRANSPH_DIM=3).
inline constexpr int dim = GRANSPH_DIM;
static_assert(dim == 2 || dim == 3, "GRANSPH_DIM must be 2 or 3");

using Vec = Eigen::Matrix<double, dim, 1>;     ///< position, velocity, acceleration (m, m/s, m/s^2)
using MatD = Eigen::Matrix<double, dim, dim>;  ///< in-plane tensor (velocity gradient, B matrix)
using Vec3 = Eigen::Vector3d;
using Vec2 = Eigen::Vector2d;  ///< a point of a plane section: the band analysis, the pictures
/// Full 3x3 tensor. Stresses are stored as a symmetric Mat3 (plane strain keeps sigma_zz);
/// tension positive, Pa.
using Mat3 = Eigen::Matrix3d;
using Index = std::int64_t;

// The functions below differ by dimension in code that would not compile in the other (a 2x2
// returned as 3x3, a cross product of a scalar), so they are chosen by the preprocessor.

/// Embed a tensor of the particle dimension in 3x3: in 2D with a zero out-of-plane row and
/// column (plane strain kinematics); in 3D it is the tensor itself.
inline Mat3 embed(const MatD& a) {
#if GRANSPH_DIM == 3
  return a;
#else
  Mat3 m = Mat3::Zero();
  m.topLeftCorner<dim, dim>() = a;
  return m;
#endif
}

/// Embed a rotation of the particle dimension in 3x3 (2D: about z, R_zz = 1).
inline Mat3 embed_rotation(const MatD& q) {
  Mat3 m = embed(q);
  if constexpr (dim == 2) m(2, 2) = 1.0;
  return m;
}

/// The rotation by the angle a (rad) about z, counter-clockwise seen from +z (in 3D the z axis
/// is kept): a sector's copies (boundary/periodic.cpp) and a 2D spin held for a time.
inline MatD rotation_about_z(double a) {
  MatD R = MatD::Identity();
  R(0, 0) = std::cos(a);
  R(0, 1) = -std::sin(a);
  R(1, 0) = std::sin(a);
  R(1, 1) = std::cos(a);
  return R;
}

/// An angular velocity or angular momentum: in 2D its component about z (the only one plane
/// motion has), in 3D the vector.
#if GRANSPH_DIM == 3
using Spin = Vec3;
inline Spin spin_zero() { return Vec3::Zero(); }
/// The velocity w x d of a rigid spin w at the offset d from its axis.
inline Vec spin_velocity(const Spin& w, const Vec& d) { return w.cross(d); }
/// d x v: the angular momentum per unit mass of the velocity v at the offset d.
inline Spin moment_of(const Vec& d, const Vec& v) { return d.cross(v); }
/// The rotation by the spin w held for the time t (Rodrigues' formula about w/|w|).
inline MatD spin_rotation(const Spin& w, double t) {
  MatD R = MatD::Identity();
  const double th = w.norm() * t;
  if (th == 0.0) return R;
  const Vec3 k = w.normalized();
  Mat3 K;
  K << 0.0, -k[2], k[1], k[2], 0.0, -k[0], -k[1], k[0], 0.0;
  R += std::sin(th) * K + (1.0 - std::cos(th)) * (K * K);
  return R;
}
#else
using Spin = double;
inline Spin spin_zero() { return 0.0; }
inline Vec spin_velocity(const Spin& w, const Vec& d) { return w * Vec(-d[1], d[0]); }
inline Spin moment_of(const Vec& d, const Vec& v) { return d[0] * v[1] - d[1] * v[0]; }
inline MatD spin_rotation(const Spin& w, double t) { return rotation_about_z(w * t); }
#endif

/// The side of a particle's cell of the given area (2D, m^2) or volume (3D, m^3): its spacing, m.
inline double cell_side(double measure) {
  if constexpr (dim == 3) return std::cbrt(measure);
  return std::sqrt(measure);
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
