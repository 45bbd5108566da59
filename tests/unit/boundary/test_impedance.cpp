// Impedance faces (boundary/impedance.hpp, Gailly & Espinosa eqs. 31-32) against closed forms:
// the traction of a half-space, the particle velocity a flyer gives an anvil, and a lumped mass
// on a dashpot face integrated the way the Simulation does (opening half kick with the last face
// force, closing half kick implicit in the face force), which must converge to the exact
// exponential at second order and dissipate exactly the kinetic energy it removes.
#include <doctest/doctest.h>

#include <cmath>

#include "gransph/boundary/impedance.hpp"

using namespace gransph;
using boundary::ImpedanceFace;

namespace {

ImpedanceFace face() {
  ImpedanceFace f;
  f.normal = Vec(0.0, 1.0);
  f.tangent = Vec(1.0, 0.0);
  f.longitudinal_impedance = 7800.0 * 5900.0;  // steel: rho c_l, Pa s/m
  f.shear_impedance = 7800.0 * 3200.0;
  return f;
}

/// A mass m on face area A with no internal force, from v0 over time T in n steps: the final
/// velocity and the work the face did (sum over half kicks of F . mean velocity, as the
/// Simulation counts boundary work).
std::pair<Vec, double> dashpot(const ImpedanceFace& f, Vec v, double m, double A, double T, int n) {
  const double dt = T / n;
  Vec F = A * boundary::face_traction(f, v, 0.0);
  double work = 0.0;
  for (int k = 0; k < n; ++k) {
    const double t = (k + 1) * dt;
    const Vec vh = v + 0.5 * dt * F / m;
    work += 0.5 * dt * F.dot(0.5 * (v + vh));
    v = boundary::implicit_face_kick(f, vh, Vec::Zero(), A, m, dt, t);
    F = A * boundary::face_traction(f, v, t);
    work += 0.5 * dt * F.dot(0.5 * (vh + v));
  }
  return {v, work};
}

}  // namespace

TEST_CASE("impedance face: traction of eq. 31") {
  ImpedanceFace f = face();
  const Vec v(2.0, -3.0);  // the normal is +y: v.n = -3 m/s moves away from the half-space
  const Vec t = boundary::face_traction(f, v, 0.0);
  CHECK(t[1] == doctest::Approx(-f.longitudinal_impedance * -3.0).epsilon(1e-14));
  CHECK(t[0] == doctest::Approx(-f.shear_impedance * 2.0).epsilon(1e-14));
  // An incoming wave u: the traction vanishes where the body moves at 2u (the free-surface
  // doubling of the wave the half-space brings), from its arrival time on.
  f.incoming_normal_velocity = -10.0;
  f.incoming_shear_velocity = 4.0;
  f.normal_arrival_time = 1e-6;
  f.shear_arrival_time = 2e-6;
  CHECK(boundary::face_traction(f, Vec(8.0, -20.0), 3e-6).norm() == doctest::Approx(0.0));
  CHECK(boundary::face_traction(f, Vec(0.0, 0.0), 0.5e-6).norm() == doctest::Approx(0.0));
  CHECK(boundary::incoming_velocity(f, 1.5e-6).isApprox(Vec(0.0, -10.0)));
}

TEST_CASE("impedance face: a flyer on an anvil of its own impedance gives half its speed (eq. 32)") {
  boundary::Flyer fl{100.0, std::atan(0.5), 4.6e7, 2.5e7};
  const auto [un, ut] = boundary::flyer_particle_velocity(fl, 4.6e7, 2.5e7);
  CHECK(un == doctest::Approx(0.5 * 100.0 * std::cos(std::atan(0.5))).epsilon(1e-14));
  CHECK(ut == doctest::Approx(0.5 * 100.0 * std::sin(std::atan(0.5))).epsilon(1e-14));
  // A rigid anvil (infinite impedance) does not move; a massless one takes the flyer's speed.
  CHECK(boundary::flyer_particle_velocity(fl, 1e30, 1e30).first == doctest::Approx(0.0));
  CHECK(boundary::flyer_particle_velocity(fl, 1e-30, 1e-30).first == doctest::Approx(100.0 * std::cos(std::atan(0.5))));
}

TEST_CASE("impedance face: a lumped mass on the dashpot converges to the exponential at second order") {
  ImpedanceFace f = face();
  f.incoming_normal_velocity = -5.0;  // from t = 0: the mass is driven to 2u = -10 m/s
  f.incoming_shear_velocity = 1.0;
  const double m = 7800.0 * 1e-5 * 1e-5, A = 1e-5;  // a 10 um particle of steel per unit depth
  const double kn = A * f.longitudinal_impedance / m, ks = A * f.shear_impedance / m;
  const double T = 3.0 / kn;
  const Vec v0(20.0, 30.0);
  // Exact: v_c(t) = 2 u_c + (v0_c - 2 u_c) exp(-k_c t) in each face direction.
  const Vec exact(2.0 + (20.0 - 2.0) * std::exp(-ks * T), -10.0 + (30.0 + 10.0) * std::exp(-kn * T));
  double prev = 0.0;
  for (const int n : {20, 40, 80, 160}) {
    const double err = (dashpot(f, v0, m, A, T, n).first - exact).norm();
    if (prev > 0.0) CHECK(prev / err == doctest::Approx(4.0).epsilon(0.05));  // second order
    prev = err;
  }
  CHECK(prev < 1e-3 * (v0 - exact).norm());
  // Without an incoming wave the face only takes energy: its work equals the kinetic energy lost,
  // to round-off (the kicks' work is the kinetic energy they change, exactly).
  ImpedanceFace rear = face();
  const auto [v, work] = dashpot(rear, v0, m, A, T, 37);
  CHECK(work < 0.0);
  CHECK(work == doctest::Approx(0.5 * m * (v.squaredNorm() - v0.squaredNorm())).epsilon(1e-10));
}
