// The material-point driver against closed forms: every path kind, mixed control, spin.
#include <doctest/doctest.h>

#include <Eigen/Eigenvalues>
#include <numbers>

#include "gransph/materials/elastic.hpp"
#include "gransph/materials/point_driver.hpp"
#include "gransph/materials/zerilli_armstrong.hpp"

using namespace gransph;
using namespace gransph::materials;

namespace {
const Elastic steel({7850.0, 200e9, 0.3});
const double E = 200e9, nu = 0.3;
const double K = E / (3 * (1 - 2 * nu)), G = E / (2 * (1 + nu)), lam = K - 2 * G / 3;

PathSegment seg(PathKind k, double rate, double duration = 1e-4) {
  PathSegment s;
  s.kind = k;
  s.rate = rate;
  s.duration = duration;
  return s;
}

std::vector<PointRow> run(const PathSegment& s, Mat3 stress0 = Mat3::Zero()) {
  Elastic::State s0;
  s0.stress = stress0;
  return drive(steel, s0, 7850.0, 0.0, {s}, {1e-7, 10, 1e-12});
}
}  // namespace

TEST_CASE("point driver: uniaxial strain and hydrostatic paths, elastic closed forms") {
  auto r = run(seg(PathKind::uniaxial_strain, -10.0));  // eps = -1e-3
  const Mat3 s = r.back().stress;
  CHECK(s(0, 0) == doctest::Approx((K + 4 * G / 3) * -1e-3).epsilon(1e-12));
  CHECK(s(1, 1) == doctest::Approx(lam * -1e-3).epsilon(1e-12));
  CHECK(r.back().time == doctest::Approx(1e-4));
  CHECK(r.size() == 101);  // every 10 of 1000 steps, plus the start
  // Density follows exp(-tr D t); the work done is the stored energy (elastic: no dissipation),
  // to the finite-strain difference between the two measures, O(eps) = 1e-3.
  CHECK(r.back().density == doctest::Approx(7850.0 * std::exp(1e-3)).epsilon(1e-12));
  CHECK(r.back().energy * r.back().density == doctest::Approx(steel.stored_energy({s})).epsilon(2e-3));
  r = run(seg(PathKind::hydrostatic, -10.0));
  CHECK(r.back().stress(2, 2) == doctest::Approx(3 * K * -1e-3).epsilon(1e-12));
}

TEST_CASE("point driver: mixed control holds the controlled stresses at their targets") {
  // Plane-strain compression with sigma_xx = 0: sigma_yy = E/(1 - nu^2) eps_yy, sigma_zz = nu sigma_yy.
  auto r = run(seg(PathKind::plane_strain_compression, -10.0));
  Mat3 s = r.back().stress;
  CHECK(std::abs(s(0, 0)) < 1e-10 * std::abs(s(1, 1)));
  CHECK(s(1, 1) == doctest::Approx(E / (1 - nu * nu) * -1e-3).epsilon(1e-9));
  CHECK(s(2, 2) == doctest::Approx(nu * s(1, 1)).epsilon(1e-9));
  // Triaxial at confinement -50 MPa from a hydrostatic -50 MPa start: sigma_yy = sigma_zz stay at
  // -50 MPa and sigma_xx - sigma_yy = E eps_xx (uniaxial stress on top of the confinement).
  PathSegment tri = seg(PathKind::triaxial, -10.0);
  tri.confining_stress = -50e6;
  r = run(tri, -50e6 * Mat3::Identity());
  s = r.back().stress;
  CHECK(s(1, 1) == doctest::Approx(-50e6).epsilon(1e-10));
  CHECK(s(2, 2) == doctest::Approx(-50e6).epsilon(1e-10));
  CHECK(s(0, 0) - s(1, 1) == doctest::Approx(E * -1e-3).epsilon(1e-9));
  // Simple shear at constant normal stress: sigma_yy held, shear grows like G gamma.
  PathSegment sh = seg(PathKind::simple_shear_constant_normal_stress, 10.0);
  sh.normal_stress = -20e6;
  r = run(sh, -20e6 * Mat3::Identity());
  s = r.back().stress;
  CHECK(s(1, 1) == doctest::Approx(-20e6).epsilon(1e-10));
  CHECK(s(0, 1) == doctest::Approx(G * 1e-3).epsilon(2e-3));  // gamma = 1e-3; spin turns it slightly
}

TEST_CASE("point driver: a superposed rigid spin gives the rotated stress") {
  const double w = 1e3;  // rad/s, a quarter turn in pi/2 ms
  PathSegment spin;
  spin.kind = PathKind::velocity_gradient;
  spin.duration = 0.5 * std::numbers::pi / w;
  spin.L << 0, -w, 0, w, 0, 0, 0, 0, 0;
  Mat3 s0;
  s0 << 3e6, 1e6, 0, 1e6, -2e6, 0, 0, 0, 5e5;
  Elastic::State st;
  st.stress = s0;
  const auto r = drive(steel, st, 7850.0, 0.0, {spin}, {1e-7, 1000, 1e-12});
  const long n = std::lround(spin.duration / 1e-7);
  const double th = n * 2.0 * std::atan(0.5 * w * spin.duration / n);
  Mat3 Q = Mat3::Identity();
  Q.topLeftCorner<2, 2>() << std::cos(th), -std::sin(th), std::sin(th), std::cos(th);
  CHECK((r.back().stress - Q * s0 * Q.transpose()).norm() < 1e-9 * s0.norm());
}

TEST_CASE("point driver: copper in uniaxial strain saturates at the flow stress") {
  ZerilliArmstrong::Params p;
  const ZerilliArmstrong cu(p);
  const auto rows =
      drive(cu, cu.initial_state(), 8600.0, 0.0, {seg(PathKind::uniaxial_strain, -1e5, 1e-6)}, {1e-9, 100, 1e-12});
  const auto& last = rows.back();
  const double eps_p = last.state[0], T = last.state[1];
  // Plastic uniaxial strain: sigma_yy - sigma_xx = sigma_y (the deviator sits on the J2 surface);
  // equivalent strain rate sqrt(2/3 D':D') = (2/3) |D_xx|.
  // The return uses the start-of-step temperature: allow the last step's heating (< 0.1%).
  CHECK(last.stress(1, 1) - last.stress(0, 0) ==
        doctest::Approx(cu.flow_stress(eps_p, T, 2.0 / 3.0 * 1e5)).epsilon(1e-3));
  CHECK(T > 298.0);
  CHECK(last.density == doctest::Approx(8600.0 * std::exp(0.1)).epsilon(1e-12));
}
