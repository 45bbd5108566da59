// von Mises (J2) plasticity against closed forms of uniaxial strain, uniaxial stress, plane
// strain and simple shear. Without an [eos] the pressure is p = K ln(rho/rho0), so the law's
// elastic response is linear in the logarithmic strain rate * t along these constant-rate paths
// and the closed forms hold to round-off (tolerances 1e-9 unless said).
#include <doctest/doctest.h>

#include <cmath>

#include "../case_text.hpp"
#include "gransph/io/case_file.hpp"
#include "gransph/materials/point_driver.hpp"
#include "gransph/materials/von_mises.hpp"

using namespace gransph;
using namespace gransph::materials;

namespace {
const double E = 200e9, nu = 0.3;
const double K = E / (3 * (1 - 2 * nu)), G = E / (2 * (1 + nu));

VonMises steel(double Y, double H = 0.0, double k = 0.0, double n = 1.0) {
  VonMises::Params p;
  p.density = 7850.0;
  p.youngs_modulus = E;
  p.poisson_ratio = nu;
  p.yield_stress = Y;
  p.hardening_modulus = H;
  p.hardening_coefficient = k;
  p.hardening_exponent = n;
  return VonMises(p);
}

PathSegment seg(PathKind kind, double rate, double duration) {
  PathSegment s;
  s.kind = kind;
  s.rate = rate;
  s.duration = duration;
  return s;
}

std::vector<PointRow> run(const VonMises& law, const PathSegment& s, double dt) {
  return drive(law, law.initial_state(), 7850.0, 0.0, {s}, {dt, 1, 1e-10});
}

/// von Mises stress from the components, written out.
double q_of(const Mat3& s) {
  const double a = s(0, 0) - s(1, 1), b = s(1, 1) - s(2, 2), c = s(2, 2) - s(0, 0);
  return std::sqrt(0.5 * (a * a + b * b + c * c) + 3.0 * (s(0, 1) * s(0, 1) + s(1, 2) * s(1, 2) + s(0, 2) * s(0, 2)));
}
}  // namespace

TEST_CASE("von_mises uniaxial strain: elastic limit -(1-nu)/(1-2nu) Y, plastic slope K + (4/3) G H/(3G+H)") {
  // Uniaxial strain eps_xx = eps: sigma_xx = (K + 4G/3) eps, sigma_yy = (K - 2G/3) eps, so
  // q = |sigma_xx - sigma_yy| = 2G |eps| reaches Y at |eps| = Y/(2G), where
  // sigma_xx = -(K + 4G/3) Y/(2G) = -(1-nu)/(1-2nu) Y (the Hugoniot elastic limit's form;
  // (K + 4G/3)/(2G) = (1-nu)/(1-2nu)). Beyond it dq = 2G deps - 3G deps_p = H deps_p, so
  // deps_p = 2G deps/(3G+H), dq = 2GH/(3G+H) deps and dsigma_xx = K deps + (2/3) dq =
  // (K + (4/3) G H/(3G+H)) deps.
  const double Y = 400e6, H = 2e9, rate = -1e3;
  const auto law = steel(Y, H);
  const auto rows = run(law, seg(PathKind::uniaxial_strain, rate, 2e-5), 1e-8);  // to eps = -2%
  const double M = K + 4 * G / 3, slope = K + 4.0 / 3.0 * G * H / (3 * G + H);
  int elastic = 0, plastic = 0;
  for (const auto& r : rows) {
    const double eps = rate * r.time;
    if (r.state[0] == 0.0) {
      ++elastic;
      CHECK(r.stress(0, 0) == doctest::Approx(M * eps).epsilon(1e-9));
      CHECK(r.stress(1, 1) == doctest::Approx((K - 2 * G / 3) * eps).epsilon(1e-9));
    } else {
      ++plastic;
    }
  }
  CHECK(elastic > 100);
  CHECK(plastic > 1000);
  // The plastic branch is a straight line: its slope, and where it meets the elastic line
  // sigma = M eps (the elastic limit), from two late rows.
  const auto& a = rows[rows.size() - 801];
  const auto& b = rows.back();
  const double ea = rate * a.time, eb = rate * b.time;
  const double s_ab = (b.stress(0, 0) - a.stress(0, 0)) / (eb - ea);
  CHECK(s_ab == doctest::Approx(slope).epsilon(1e-9));
  const double e_star = (a.stress(0, 0) - s_ab * ea) / (M - s_ab);
  CHECK(M * e_star == doctest::Approx(-(1 - nu) / (1 - 2 * nu) * Y).epsilon(1e-9));
  CHECK(e_star == doctest::Approx(-Y / (2 * G)).epsilon(1e-9));
  // And the plastic strain: eps_p = (2G |eps| - Y)/(3G + H).
  CHECK(b.state[0] == doctest::Approx((2 * G * std::abs(eb) - Y) / (3 * G + H)).epsilon(1e-9));
}

TEST_CASE("von_mises uniaxial strain with power hardening: eps_p solves 2G|eps| - 3G eps_p = Y + k eps_p^n") {
  // Along a proportional path q = 2G |eps| - 3G eps_p holds at every step (elastic trial minus
  // the return), and the return puts q on sigma_y(eps_p): one scalar equation, solved here by
  // bisection; then sigma_xx = K eps - (2/3) sigma_y(eps_p) in compression. n = 0.4 < 1: the
  // slope is infinite at eps_p = 0, where the first plastic step starts.
  const double Y = 300e6, k = 500e6, n = 0.4, rate = -1e3;
  const auto law = steel(Y, 0.0, k, n);
  const auto rows = run(law, seg(PathKind::uniaxial_strain, rate, 5e-5), 1e-8);  // to eps = -5%
  for (std::size_t i = 0; i < rows.size(); i += 250) {
    const auto& r = rows[i];
    const double eps = rate * r.time;
    auto f = [&](double ep) { return 2 * G * std::abs(eps) - 3 * G * ep - (Y + k * std::pow(ep, n)); };
    double ep = 0.0;
    if (f(0.0) > 0) {
      double lo = 0.0, hi = std::abs(eps);
      for (int it = 0; it < 200; ++it) {
        const double mid = 0.5 * (lo + hi);
        (f(mid) > 0 ? lo : hi) = mid;
      }
      ep = 0.5 * (lo + hi);
    }
    CAPTURE(eps);
    CHECK(r.state[0] == doctest::Approx(ep).epsilon(1e-9));
    const double sy = ep > 0 ? Y + k * std::pow(ep, n) : 2 * G * std::abs(eps);
    CHECK(r.stress(0, 0) == doctest::Approx(K * eps - 2.0 / 3.0 * sy).epsilon(1e-9));
  }
  CHECK(rows.back().state[0] > 0.02);
}

TEST_CASE("von_mises perfect plasticity: the von Mises stress stays at Y after yield (1e-9)") {
  const double Y = 250e6;
  const auto law = steel(Y);
  // Plane-strain compression: D_yy = rate, D_zz = 0, sigma_xx = 0 by mixed control.
  auto rows = run(law, seg(PathKind::plane_strain_compression, -1e3, 1e-5), 1e-8);
  int plastic = 0;
  for (const auto& r : rows) {
    if (r.state[0] > 0) {
      ++plastic;
      CHECK(q_of(r.stress) == doctest::Approx(Y).epsilon(1e-9));
    } else {
      CHECK(q_of(r.stress) <= Y * (1 + 1e-12));
    }
  }
  CHECK(plastic > 500);
  // Simple shear with its spin, to gamma = 0.5: q = Y after yield, the pressure zero (isochoric).
  rows = run(law, seg(PathKind::simple_shear, 1e4, 5e-5), 1e-8);
  plastic = 0;
  for (const auto& r : rows) {
    if (r.state[0] > 0) {
      ++plastic;
      CHECK(q_of(r.stress) == doctest::Approx(Y).epsilon(1e-9));
    }
    CHECK(std::abs(r.stress.trace()) < 1e-6 * Y);
  }
  CHECK(plastic > 4000);
}

TEST_CASE("von_mises uniaxial stress with linear hardening: slope E H/(E+H) after yield (1e-6)") {
  // The triaxial path with confining_stress = 0 is uniaxial stress: sigma = E eps up to Y, then
  // d sigma = E (d eps - d eps_p) = H d eps_p, so d sigma/d eps = E H/(E + H).
  const double Y = 400e6, H = 5e9;
  const auto law = steel(Y, H);
  auto s = seg(PathKind::triaxial, 1e3, 1e-5);  // tension to eps = 1%
  s.confining_stress = 0.0;
  const auto rows = run(law, s, 1e-8);
  for (const auto& r : rows)
    if (r.state[0] == 0.0) CHECK(r.stress(0, 0) == doctest::Approx(E * 1e3 * r.time).epsilon(1e-9));
  const auto& a = rows[rows.size() - 501];
  const auto& b = rows.back();
  REQUIRE(a.state[0] > 0);
  CHECK((b.stress(0, 0) - a.stress(0, 0)) / (1e3 * (b.time - a.time)) ==
        doctest::Approx(E * H / (E + H)).epsilon(1e-6));
  CHECK(b.stress(0, 0) == doctest::Approx(Y + H * b.state[0]).epsilon(1e-9));
  CHECK(std::abs(b.stress(1, 1)) < 1e-9 * b.stress(0, 0));
}

TEST_CASE("von_mises: the Taylor bar steel (sigma_y = 0.6 GPa, Mie-Grueneisen) read from a case file") {
  // The material of cases/verification/taylor_bar.toml written inline: perfectly plastic, the
  // pressure from the Mie-Grueneisen EOS (C = 3630 m/s, S = 1.8, gamma0 = 1.81).
  const std::string text =
      "[simulation]\nend_time = 1e-6\ncfl = 0.3\n[sph]\nkernel = \"cubic_spline\"\nh_over_dx = 1.5\n"
      "[[materials]]\nname = \"steel\"\nmodel = \"von_mises\"\ndensity = 7850.0\nyoungs_modulus = 200e9\n"
      "poisson_ratio = 0.29\nyield_stress = 0.6e9\n"
      "eos = { model = \"mie_gruneisen\", sound_speed = 3630.0, s1 = 1.8, s2 = 0.0, s3 = 0.0, gamma0 = 1.81, a = 0.0 "
      "}\n"
      "[[bodies]]\nname = \"b\"\nmaterial = \"steel\"\ndx = 1e-3\n"
      "geometry = { shape = \"disc\", center = [0.0, 0.0], radius = 0.005 }\n";
  const auto law = std::get<VonMises>(testing::read_case_text("von_mises.toml", text).materials[0].law);
  CHECK(law.params().yield_stress == 0.6e9);
  CHECK(law.params().hardening_modulus == 0.0);
  REQUIRE(law.params().eos.has_value());
  CHECK(law.params().eos->rho0 == 7850.0);
  // Uniaxial strain to 5% at 1e5/s: the deviator sits at 0.6 GPa, and the pressure is the
  // Mie-Grueneisen one at the row's density and the previous row's energy (the law takes the
  // start-of-step energy): rho0 C^2 mu (1 + (1 - gamma0/2) mu)/(1 - (S - 1) mu)^2 + gamma0 rho0 e.
  const auto rows =
      drive(law, law.initial_state(), 7850.0, 0.0, {seg(PathKind::uniaxial_strain, -1e5, 5e-7)}, {1e-10, 1, 1e-12});
  const auto& r = rows.back();
  const auto& prev = rows[rows.size() - 2];
  CHECK(r.stress(1, 1) - r.stress(0, 0) == doctest::Approx(0.6e9).epsilon(1e-9));
  const double mu = r.density / 7850.0 - 1.0;
  const double p = 7850.0 * 3630.0 * 3630.0 * mu * (1 + (1 - 0.905) * mu) / ((1 - 0.8 * mu) * (1 - 0.8 * mu)) +
                   1.81 * 7850.0 * prev.energy;
  CHECK(-r.stress.trace() / 3.0 == doctest::Approx(p).epsilon(1e-12));
  CHECK(law.wave_speed(VonMises::State{}, 7850.0) ==
        doctest::Approx(std::sqrt(3630.0 * 3630.0 + 4.0 / 3.0 * 200e9 / (2 * 1.29) / 7850.0)).epsilon(1e-5));
}

TEST_CASE("von_mises without an EOS: p = K ln(rho/rho0), K = E/(3(1 - 2 nu))") {
  const auto law = steel(400e6);
  VonMises::State s = law.initial_state();
  s.density = 7850.0 * 1.01;
  const auto r = law.update(s, Mat3::Zero(), Mat3::Zero(), 1e-9).state;
  CHECK(-r.stress.trace() / 3.0 == doctest::Approx(K * std::log(1.01)).epsilon(1e-12));
  CHECK(law.bulk_sound_speed(r, 7850.0) == doctest::Approx(std::sqrt(K / 7850.0)).epsilon(1e-12));
  CHECK(law.stored_energy(r) == doctest::Approx(std::pow(K * std::log(1.01), 2) / (2 * K)).epsilon(1e-12));
}

TEST_CASE("von_mises: the flow stress's slope is its derivative; bad parameters name their key") {
  const auto law = steel(300e6, 1e9, 500e6, 0.4);
  const auto fl = law.flow_at(0.0, 0.0);
  for (const double e : {1e-4, 0.01, 0.3}) {
    const double h = 1e-4 * e;
    CHECK(fl.slope(e) == doctest::Approx((fl.stress(e + h) - fl.stress(e - h)) / (2 * h)).epsilon(1e-6));
  }
  CHECK(law.flow_stress(0.0) == 300e6);
  CHECK(law.flow_stress(0.25) == doctest::Approx(300e6 + 0.25e9 + 500e6 * std::pow(0.25, 0.4)).epsilon(1e-15));
  VonMises::Params p;
  p.yield_stress = 0.0;
  CHECK_THROWS_WITH_AS(VonMises{p}, doctest::Contains("yield_stress"), std::invalid_argument);
  p = {};
  p.hardening_exponent = 0.0;
  CHECK_THROWS_WITH_AS(VonMises{p}, doctest::Contains("hardening_exponent"), std::invalid_argument);
  p = {};
  p.hardening_modulus = -1e9;
  CHECK_THROWS_WITH_AS(VonMises{p}, doctest::Contains("hardening_modulus"), std::invalid_argument);
}
