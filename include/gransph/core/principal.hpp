#pragma once
// Principal values and directions of a symmetric 3x3 tensor, sorted s1 >= s2 >= s3.
//
// Plane strain (the SPH solver's stresses) keeps sigma_xz = sigma_yz = 0: then sigma_zz is a
// principal value and the in-plane pair is the closed form of the 2x2 block,
//   s = m +- r,  m = (a + d)/2,  r = sqrt(((a - d)/2)^2 + b^2),  direction of m + r ~ (r + (a - d)/2, b),
// exact to round-off and several times cheaper than the iterative solver, which any other tensor
// (the material-point driver's 3D paths) takes.
#include <Eigen/Eigenvalues>
#include <array>
#include <cmath>
#include <utility>

#include "gransph/core/types.hpp"

namespace gransph {

struct Principal {
  std::array<double, 3> values;  ///< s1 >= s2 >= s3
  Mat3 vectors;                  ///< column k: the unit direction of values[k]
};

namespace detail {
inline bool plane_block(const Mat3& s) { return s(0, 2) == 0.0 && s(1, 2) == 0.0 && s(2, 0) == 0.0 && s(2, 1) == 0.0; }
/// The in-plane pair's mean m and radius r (the values m + r, m - r).
inline std::pair<double, double> plane_pair(const Mat3& s) {
  const double b = 0.5 * (s(0, 1) + s(1, 0));
  return {0.5 * (s(0, 0) + s(1, 1)), std::sqrt(0.25 * (s(0, 0) - s(1, 1)) * (s(0, 0) - s(1, 1)) + b * b)};
}
}  // namespace detail

/// Principal values (descending) and directions of the symmetric tensor s.
inline Principal principal(const Mat3& s) {
  Principal out;
  if (detail::plane_block(s)) {
    const auto [m, r] = detail::plane_pair(s);
    // The direction of m + r: (h + r, b) or, the stable form when h < 0, (b, r - h), h = (a - d)/2;
    // (-sn, c) is that of m - r; z the third. An isotropic block (r = 0) takes the axes.
    const double h = 0.5 * (s(0, 0) - s(1, 1)), b = 0.5 * (s(0, 1) + s(1, 0));
    double c = h >= 0 ? h + r : b, sn = h >= 0 ? b : r - h;
    const double len = std::sqrt(c * c + sn * sn);
    if (len > 0) {
      c /= len;
      sn /= len;
    } else {
      c = 1.0;
      sn = 0.0;
    }
    std::array<std::pair<double, Vec3>, 3> e{
        {{m + r, Vec3(c, sn, 0.0)}, {m - r, Vec3(-sn, c, 0.0)}, {s(2, 2), Vec3(0.0, 0.0, 1.0)}}};
    if (e[2].first > e[1].first) std::swap(e[2], e[1]);
    if (e[1].first > e[0].first) std::swap(e[1], e[0]);
    for (int k = 0; k < 3; ++k) {
      out.values[static_cast<std::size_t>(k)] = e[static_cast<std::size_t>(k)].first;
      out.vectors.col(k) = e[static_cast<std::size_t>(k)].second;
    }
    return out;
  }
  const Eigen::SelfAdjointEigenSolver<Mat3> es(s);  // ascending
  out.values = {es.eigenvalues()[2], es.eigenvalues()[1], es.eigenvalues()[0]};
  out.vectors = es.eigenvectors().rowwise().reverse();
  return out;
}

/// Principal values only (descending).
inline std::array<double, 3> principal_values(const Mat3& s) {
  if (detail::plane_block(s)) {
    const auto [m, r] = detail::plane_pair(s);
    std::array<double, 3> v{m + r, m - r, s(2, 2)};
    if (v[2] > v[1]) std::swap(v[2], v[1]);
    if (v[1] > v[0]) std::swap(v[1], v[0]);
    return v;
  }
  const Eigen::SelfAdjointEigenSolver<Mat3> es(s, Eigen::EigenvaluesOnly);
  return {es.eigenvalues()[2], es.eigenvalues()[1], es.eigenvalues()[0]};
}

}  // namespace gransph
