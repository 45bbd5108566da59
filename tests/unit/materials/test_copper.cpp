// Copper (Zerilli-Armstrong + Mie-Grueneisen) against closed forms and the check values of
// cases/materials/README.md ("Copper").
#include <doctest/doctest.h>

#include <cmath>

#include "gransph/core/tensor.hpp"
#include "gransph/io/case_file.hpp"
#include "gransph/io/toml_reader.hpp"
#include "gransph/materials/zerilli_armstrong.hpp"

using namespace gransph;
using materials::ZerilliArmstrong;

namespace {
ZerilliArmstrong copper() {
  // The shipped parameter file, read through the case reader.
  const std::string path = std::string(GRANSPH_SOURCE_DIR) + "/cases/materials/copper.toml";
  const std::string case_text =
      "[simulation]\nend_time = 1e-6\ncfl = 0.3\n[sph]\nkernel = \"cubic_spline\"\n"
      "h_over_dx = 1.5\n[[materials]]\nname = \"cu\"\nfile = \"" +
      path +
      "\"\n"
      "[[bodies]]\nname = \"b\"\nmaterial = \"cu\"\ndx = 1e-3\n"
      "geometry = { shape = \"disc\", center = [0.0, 0.0], radius = 0.005 }\n";
  const auto tmp = std::string("/tmp/gransph_copper_case.toml");
  FILE* f = std::fopen(tmp.c_str(), "w");
  std::fputs(case_text.c_str(), f);
  std::fclose(f);
  return std::get<ZerilliArmstrong>(io::read_case(tmp).materials[0].law);
}
}  // namespace

TEST_CASE("Zerilli-Armstrong flow stress at 298 K and 1e4/s: 214, 421, 576 MPa (cases/materials/README.md)") {
  const auto cu = copper();
  CHECK(cu.flow_stress(0.1, 298.0, 1e4) == doctest::Approx(214e6).epsilon(0.005));
  CHECK(cu.flow_stress(0.5, 298.0, 1e4) == doctest::Approx(421e6).epsilon(0.005));
  CHECK(cu.flow_stress(1.0, 298.0, 1e4) == doctest::Approx(576e6).epsilon(0.005));
  // Below the reference rate the rate term is off (epsdot* floored at 1): the quasi-static value.
  CHECK(cu.flow_stress(0.5, 298.0, 1e-3) ==
        doctest::Approx(46.5e6 + 890e6 * std::sqrt(0.5) * std::exp(-0.0028 * 298.0)).epsilon(1e-12));
  CHECK(cu.shear_modulus() == doctest::Approx(125e9 / (2 * 1.359)));
}

TEST_CASE("Mie-Grueneisen pressure against the LS-DYNA formula, hand-evaluated") {
  const auto cu = copper();
  const auto& eos = cu.params().eos;
  const double rc2 = 8600.0 * 3958.0 * 3958.0;  // rho0 C^2 = 1.347255e11 Pa
  // Compressed, mu = 0.1, E = 0: rho0 C^2 mu (1 + (1 - 1) mu) / (1 - 0.497 mu)^2.
  CHECK(eos.pressure(8600.0 * 1.1, 0.0) == doctest::Approx(rc2 * 0.1 / (0.9503 * 0.9503)).epsilon(1e-12));
  // With energy: + gamma0 E.
  CHECK(eos.pressure(8600.0 * 1.1, 2e9) == doctest::Approx(rc2 * 0.1 / (0.9503 * 0.9503) + 4e9).epsilon(1e-12));
  // Expanded, mu = -0.05: rho0 C^2 mu + gamma0 E.
  CHECK(eos.pressure(8600.0 * 0.95, 1e9) == doctest::Approx(-0.05 * rc2 + 2e9).epsilon(1e-12));
  // Continuous at mu = 0 and the bulk modulus there is rho0 C^2.
  CHECK(eos.pressure(8600.0, 0.0) == 0.0);
  CHECK(eos.dp_drho(8600.0, 0.0) == doctest::Approx(3958.0 * 3958.0).epsilon(1e-6));
}

TEST_CASE("J2 radial return is exact: on the yield surface, along the trial direction, heat from plastic work") {
  const auto cu = copper();
  auto s = cu.initial_state();
  Mat3 D = Mat3::Zero();
  D(0, 1) = D(1, 0) = 5e4;  // pure shear, 1/s
  const double dt = 2e-8;
  double eps_prev = 0;
  int plastic_steps = 0;
  for (int k = 0; k < 400; ++k) {
    const auto s0 = s;
    s = cu.update(s0, D, Mat3::Zero(), dt).state;
    const double rate = std::sqrt(2.0 / 3.0 * ddot(D, D));
    if (s.plastic_strain > eps_prev) {
      ++plastic_steps;
      const double q = von_mises(s.stress);
      CHECK(q == doctest::Approx(cu.flow_stress(s.plastic_strain, s0.temperature, rate)).epsilon(1e-10));
      // Heat: dT = chi sigma_y d eps_p / (rho c_p).
      const double dT = 0.9 * cu.flow_stress(s.plastic_strain, s0.temperature, rate) * (s.plastic_strain - eps_prev) /
                        (s.density * 385.0);
      CHECK(s.temperature - s0.temperature == doctest::Approx(dT).epsilon(1e-10));
    } else {
      CHECK(von_mises(s.stress) <= cu.flow_stress(s.plastic_strain, s0.temperature, rate) * (1 + 1e-12));
    }
    eps_prev = s.plastic_strain;
  }
  CHECK(plastic_steps > 300);
  // Pure shear keeps the density and the pressure at zero, and the stress a pure shear.
  CHECK(std::abs(pressure(s.stress)) < 1e-6);
  CHECK(std::abs(s.stress(0, 0)) < 1e-3);
  // Engineering shear 2 D01 t = 0.8, of which tau/G elastic: eps_p = (0.8 - tau/G)/sqrt(3)
  // (rotation of the axes is off: W = 0).
  const double tau = s.stress(0, 1);
  CHECK(s.plastic_strain == doctest::Approx((0.8 - tau / cu.shear_modulus()) / std::sqrt(3.0)).epsilon(1e-9));
}

TEST_CASE("copper parameters out of range are rejected, naming the parameter") {
  ZerilliArmstrong::Params p;
  p.taylor_quinney = 1.5;
  CHECK_THROWS_WITH_AS(ZerilliArmstrong{p}, doctest::Contains("taylor_quinney"), std::invalid_argument);
  p = {};
  p.specific_heat = 0;
  CHECK_THROWS_WITH_AS(ZerilliArmstrong{p}, doctest::Contains("specific_heat"), std::invalid_argument);
}
