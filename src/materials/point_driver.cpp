#include "gransph/materials/point_driver.hpp"

#include <cstdio>

namespace gransph::materials {

std::string format_time(double t) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", t);
  return b;
}

Mat3 path_velocity_gradient(const PathSegment& s, const std::vector<double>& u) {
  Mat3 L = Mat3::Zero();
  switch (s.kind) {
    case PathKind::velocity_gradient:
      L = s.L;
      break;
    case PathKind::hydrostatic:
      L = s.rate * Mat3::Identity();
      break;
    case PathKind::uniaxial_strain:
      L(0, 0) = s.rate;
      break;
    case PathKind::simple_shear:
      L(0, 1) = s.rate;
      break;  // v_x = gamma_dot y: D_xy = W_xy = rate/2
    case PathKind::simple_shear_constant_normal_stress:
      L(0, 1) = s.rate;
      L(1, 1) = u.at(0);
      break;
    case PathKind::plane_strain_compression:
      L(1, 1) = s.rate;
      L(0, 0) = u.at(0);
      break;
    case PathKind::triaxial:
      L(0, 0) = s.rate;
      L(1, 1) = u.at(0);
      L(2, 2) = u.at(1);
      break;
  }
  return L;
}

std::vector<int> mixed_components(const PathSegment& s) {
  switch (s.kind) {
    case PathKind::simple_shear_constant_normal_stress:
      return {1};
    case PathKind::plane_strain_compression:
      return {0};
    case PathKind::triaxial:
      return {1, 2};
    default:
      return {};
  }
}

std::vector<double> mixed_targets(const PathSegment& s) {
  switch (s.kind) {
    case PathKind::simple_shear_constant_normal_stress:
      return {s.normal_stress};
    case PathKind::plane_strain_compression:
      return {0.0};
    case PathKind::triaxial:
      return {s.confining_stress, s.confining_stress};
    default:
      return {};
  }
}

}  // namespace gransph::materials
