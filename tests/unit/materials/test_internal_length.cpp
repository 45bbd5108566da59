// The Anand-Gu law's internal length (cases/materials/README.md "Internal length"): the
// distortion strength carries g (gamma1 - gamma1_bar) from the state's gamma1_excess. Its
// closed-form limits: no excess is the local law bit for bit; an excess e shifts phi1 at a
// given stress by exactly -g e (the critical plane does not depend on the cohesion, eqs. 4-7);
// the shift is bounded to keep 0 <= c < s*; both keys or neither.
#include <doctest/doctest.h>

#include <cmath>
#include <stdexcept>

#include "gransph/core/principal.hpp"
#include "gransph/materials/anand_gu.hpp"

using namespace gransph;
using namespace gransph::materials;
using namespace gransph::materials::anand_gu;

namespace {
Params sic() {  // cases/materials/sic_text_mu_cv.toml
  Params p;
  p.solid_density = 3210;
  p.dense_youngs_modulus = 415e9;
  p.dense_poisson_ratio = 0.16;
  p.mu_cv = 0.5;
  p.mu0 = 0.5;
  p.initial_relative_density = 0.85;
  p.relaxation_time = 0.0;  // rate independent: the stress is the return's (w = 1 in eq. 27)
  return p;
}
Params with_length(double R, double g) {
  Params p = sic();
  p.nonlocal_length = R;
  p.gradient_modulus = g;
  return p;
}
/// Compress (uniaxial strain) then shear: `steps` steps of dt with the state's excess held at e.
AnandGu::State drive(const AnandGu& law, double e, int steps, double dt = 1e-9) {
  auto s = law.initial_state();
  for (int k = 0; k < steps; ++k) {
    Mat3 L = Mat3::Zero();
    if (k < steps / 3)
      L(1, 1) = -2e5;
    else
      L(0, 1) = 1e6;
    const Mat3 D = 0.5 * (L + L.transpose()), W = 0.5 * (L - L.transpose());
    s.gamma1_excess = e;
    auto r = law.update(s, D, W, dt);
    REQUIRE(r.ok());
    s = r.state;
  }
  return s;
}
}  // namespace

TEST_CASE("internal length: with no excess the law is the local law, bit for bit") {
  const AnandGu local(sic()), nonlocal(with_length(200e-6, 1e9));
  const auto a = drive(local, 0.0, 600), b = drive(nonlocal, 0.0, 600);
  CHECK(a.gamma1 > 0.05);  // the path is plastic
  CHECK(a.stress == b.stress);
  CHECK(a.eta == b.eta);
  CHECK(a.mu == b.mu);
  CHECK(a.gamma1 == b.gamma1);
}

TEST_CASE("internal length: an excess e raises the distortion strength by exactly g e") {
  const double g = 1e9, e = 0.02;  // 20 MPa, well inside the bounds
  const AnandGu law(with_length(200e-6, g));
  auto s = drive(law, e, 600);
  REQUIRE(s.gamma1 > 0.05);
  REQUIRE((s.active == AnandGu::main_plane || s.active == AnandGu::main_plane_cap));
  const auto ps = principal_values(s.stress);
  const double c = cohesion(sic(), s.eta);
  // On the shifted surface (the return's consistency) and g e above the local one.
  const double on = distortion(sic(), ps, s.mu, c + g * e, Corner::none).phi1;
  const double local = distortion(sic(), ps, s.mu, c, Corner::none).phi1;
  CHECK(std::abs(on) < 1e-6 * g * e);
  CHECK(local == doctest::Approx(g * e).epsilon(1e-6));
  // derive() reports phi1 on the surface of the state's own excess.
  law.derive(s);
  CHECK(std::abs(s.phi1) < 1e-6 * g * e);
}

TEST_CASE("internal length: the shift keeps the effective cohesion in [0, 0.9 s*]") {
  const AnandGu law(with_length(200e-6, 1e9));
  auto s = law.initial_state();
  const double c = cohesion(sic(), s.eta);
  REQUIRE(c > 0);
  s.gamma1_excess = 1e-3;
  CHECK(law.step_params(s).cohesion_shift == doctest::Approx(1e6));
  s.gamma1_excess = 10.0;  // 10 GPa asked
  CHECK(law.step_params(s).cohesion_shift == doctest::Approx(0.9 * sic().s_star - c));
  s.gamma1_excess = -10.0;
  CHECK(law.step_params(s).cohesion_shift == doctest::Approx(-c));
  CHECK(cohesion(law.step_params(s), s.eta) == doctest::Approx(0.0).epsilon(1e-9));
}

TEST_CASE("internal length: nonlocal_length and gradient_modulus come together or not at all") {
  CHECK_NOTHROW(AnandGu(with_length(0, 0)));
  CHECK_NOTHROW(AnandGu(with_length(1e-4, 1e8)));
  CHECK_THROWS_AS(AnandGu(with_length(1e-4, 0)), std::invalid_argument);
  CHECK_THROWS_AS(AnandGu(with_length(0, 1e8)), std::invalid_argument);
  CHECK_THROWS_AS(AnandGu(with_length(-1e-4, 1e8)), std::invalid_argument);
}

TEST_CASE("internal length: gradient_length takes a modulus and excludes nonlocal_length") {
  auto gradient = [](double R, double l, double g) {
    auto p = with_length(R, g);
    p.gradient_length = l;
    return p;
  };
  CHECK_NOTHROW(AnandGu(gradient(0, 1e-4, 2e7)));
  CHECK(AnandGu(gradient(0, 1e-4, 2e7)).gradient_length() == 1e-4);
  CHECK_THROWS_AS(AnandGu(gradient(0, 1e-4, 0)), std::invalid_argument);       // a length, no modulus
  CHECK_THROWS_AS(AnandGu(gradient(1e-4, 1e-4, 2e7)), std::invalid_argument);  // both forms
  CHECK_THROWS_AS(AnandGu(gradient(0, -1e-4, 2e7)), std::invalid_argument);
}
