#include "gransph/boundary/impedance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gransph::boundary {

Vec incoming_velocity(const ImpedanceFace& f, double t) {
  const double un = t >= f.normal_arrival_time ? f.incoming_normal_velocity : 0.0;
  const double ut = t >= f.shear_arrival_time ? f.incoming_shear_velocity : 0.0;
  return un * f.normal + ut * f.tangent;
}

Vec face_traction(const ImpedanceFace& f, const Vec& v, double t) {  // eq. 31
  const Vec u = incoming_velocity(f, t);
  const double tn = -f.longitudinal_impedance * (v.dot(f.normal) - 2.0 * u.dot(f.normal));
  const double tt = -f.shear_impedance * (v.dot(f.tangent) - 2.0 * u.dot(f.tangent));
  return tn * f.normal + tt * f.tangent;
}

Vec implicit_face_kick(const ImpedanceFace& f, const Vec& v_half, const Vec& a_int, double area, double mass,
                       double dt, double t) {
  const Vec u = incoming_velocity(f, t);
  auto component = [&](const Vec& e, double Z) {
    const double k = 0.5 * dt * area * Z / mass;
    return (v_half.dot(e) + 0.5 * dt * a_int.dot(e) + 2.0 * k * u.dot(e)) / (1.0 + k);
  };
  return component(f.normal, f.longitudinal_impedance) * f.normal + component(f.tangent, f.shear_impedance) * f.tangent;
}

FaceRows face_particles(const particles::ParticleSet& p, const particles::Body& body, const Vec& normal) {
  double top = -std::numeric_limits<double>::infinity();
  for (Index i = body.begin; i < body.end; ++i) top = std::max(top, p.x[i].dot(normal));
  FaceRows out;
  double next = -std::numeric_limits<double>::infinity();  // the nearest row inward
  for (Index i = body.begin; i < body.end; ++i) {
    const double d = p.x[i].dot(normal);
    if (d > top - 0.5 * body.dx) out.ids.push_back(i);
    else next = std::max(next, d);
  }
  out.row_spacing = std::isfinite(next) ? top - next : body.dx;
  return out;
}

std::pair<double, double> flyer_particle_velocity(const Flyer& fl, double Zla, double Zsa) {  // eq. 32
  const double un = fl.longitudinal_impedance / (fl.longitudinal_impedance + Zla) * fl.velocity * std::cos(fl.skew_angle);
  const double ut = fl.shear_impedance / (fl.shear_impedance + Zsa) * fl.velocity * std::sin(fl.skew_angle);
  return {un, ut};
}

}  // namespace gransph::boundary
