// Duvaut-Lions rate dependence of the Anand-Gu law (Gailly & Espinosa 2001, eqs. 27-29) in its
// backward-Euler form: convergence in dt at fixed T_R on uniaxial compaction and on shear at
// constant normal stress, the volume bound of compaction, elastic unloading at any T_R, and the
// relaxation of a held strain against the closed-form exponential.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "gransph/core/tensor.hpp"
#include "gransph/materials/anand_gu.hpp"
#include "gransph/materials/point_driver.hpp"

using namespace gransph;
using namespace gransph::materials;
using namespace gransph::materials::anand_gu;

namespace {

constexpr double kEta0 = 0.378;

// Table 3 with the text's friction (mu_cv = mu0 = 0.5, the shipped al2o3_text_mu_cv set).
Params text_reading(double TR) {
  Params p;
  p.mu_cv = 0.5;
  p.mu0 = 0.5;
  p.relaxation_time = TR;
  return p;
}

struct Compaction {
  AnandGu::State end;
  double worst_volume_excess = -std::numeric_limits<double>::infinity();  // max of ln(eta/eta0) + ln(V/V0)
};

// Uniaxial strain D_xx = rate (< 0) for `duration` at the fixed step dt, by the law's own update
// (the SPH loop's call). Each step checks the volume bound: the plastic compaction ln(eta/eta0)
// cannot exceed the total, -ln(V/V0), under a compressive pressure (the elastic volume change
// is itself a compaction then, so the bound holds with room to spare).
Compaction compact(const Params& p, double dt, double rate, double duration) {
  const AnandGu law(p, kEta0);
  Compaction c{law.initial_state()};
  Mat3 D = Mat3::Zero();
  D(0, 0) = rate;
  const long n = std::lround(duration / dt);
  for (long k = 1; k <= n; ++k) {
    c.end = law.update(c.end, D, Mat3::Zero(), dt).state;
    c.worst_volume_excess = std::max(c.worst_volume_excess, std::log(c.end.eta / kEta0) + rate * dt * k);
  }
  return c;
}

// Relative differences of eta, sigma_xx, sigma_yy and mu from a reference state.
std::array<double, 4> differences(const AnandGu::State& a, const AnandGu::State& ref) {
  return {std::abs(a.eta - ref.eta) / ref.eta, std::abs(a.stress(0, 0) - ref.stress(0, 0)) / std::abs(ref.stress(0, 0)),
          std::abs(a.stress(1, 1) - ref.stress(1, 1)) / std::abs(ref.stress(1, 1)), std::abs(a.mu - ref.mu) / ref.mu};
}

}  // namespace

TEST_CASE(
    "Duvaut-Lions uniaxial compaction: first-order convergence in dt at fixed T_R, eta within the strain's bound") {
  // The path on which the paper's exponential eq. 28 overshot eta: L_xx = -2e6 1/s, here for
  // 1e-7 s (ln V/V0 = -0.2), T_R = 1e-10 s; dt/T_R from 1e2 down to 1e-1 against a reference
  // at dt = T_R/100.
  const double TR = 1e-10, rate = -2e6, duration = 1e-7;
  const Params p = text_reading(TR);
  const Compaction ref = compact(p, TR / 100, rate, duration);
  CHECK(ref.worst_volume_excess <= 1e-12);
  // The rate effect is real at this T_R: the rate-independent end state is far from it.
  const Compaction ri = compact(text_reading(0.0), TR / 100, rate, duration);
  CHECK(differences(ri.end, ref.end)[1] > 0.05);
  std::vector<std::array<double, 4>> err;
  for (const double ratio : {100.0, 10.0, 1.0, 0.1}) {
    CAPTURE(ratio);
    const Compaction c = compact(p, ratio * TR, rate, duration);
    // The bound at every step and every dt (the paper's exponential form broke it by 0.17 in
    // ln eta at dt = 2 T_R: eta 0.818 where the strain allowed 0.689).
    CHECK(c.worst_volume_excess <= 1e-12);
    err.push_back(differences(c.end, ref.end));
  }
  for (std::size_t q = 0; q < 3; ++q) {  // eta, sigma_xx, sigma_yy (mu does not move in compaction)
    CAPTURE(q);
    for (std::size_t k = 0; k < err.size(); ++k) CAPTURE(err[k][q]);
    // Monotone in dt, and first order at the fine end: with e(dt) = C (dt - dt_ref) the ratio
    // e(T_R)/e(T_R/10) is 99/9 = 11; accepted 11 within a factor 1.5 (observed order 0.8-1.2).
    for (std::size_t k = 1; k < err.size(); ++k) CHECK(err[k][q] < err[k - 1][q]);
    CHECK(err[2][q] / err[3][q] > 11.0 / 1.5);
    CHECK(err[2][q] / err[3][q] < 11.0 * 1.5);
    CHECK(err[3][q] < 1e-2);  // dt = T_R/10: within 1% of the reference
  }
}

TEST_CASE("Duvaut-Lions shear at constant normal stress: first-order convergence in dt at fixed T_R") {
  // A dense layer (eta = 0.9) under -200 MPa (cap inactive) sheared at 1e4 1/s for 2e-5 s
  // (gamma = 0.2) with T_R = 1e-7 s (the overstress 2 G T_R gamma-dot is about 10% of the
  // strength): friction hardens from mu0 = 0.5 (eq. 10) and the layer dilates (eq. 14).
  const double TR = 1e-7, eta = 0.9, p0 = 200e6;
  const Params p = text_reading(TR);
  const AnandGu law(p, eta);
  AnandGu::State s0 = law.initial_state();
  s0.stress = -p0 * Mat3::Identity();
  PathSegment shear;
  shear.kind = PathKind::simple_shear_constant_normal_stress;
  shear.rate = 1e4;
  shear.duration = 2e-5;
  shear.normal_stress = -p0;
  auto end = [&](const Params& q, double dt) {
    const AnandGu l(q, eta);
    const auto rows = drive(l, s0, 3970 * eta, 0.0, {shear}, {dt, 1000000, 1e-12});
    const auto& last = rows.back();
    AnandGu::State st;
    st.stress = last.stress;
    st.eta = last.state[0];
    st.mu = last.state[1];
    return st;
  };
  const AnandGu::State ref = end(p, TR / 100);
  const AnandGu::State ri = end(text_reading(0.0), TR / 100);
  CHECK(ref.mu > p.mu0 * 1.01);                                                            // the friction evolved
  CHECK(ref.eta < eta);                                                                    // the layer dilated
  CHECK(std::abs(ref.stress(0, 1) - ri.stress(0, 1)) > 0.05 * std::abs(ri.stress(0, 1)));  // the rate effect
  std::vector<std::array<double, 4>> err;
  for (const double ratio : {100.0, 10.0, 1.0, 0.1}) {
    const AnandGu::State st = end(p, ratio * TR);
    err.push_back({std::abs(st.stress(0, 1) - ref.stress(0, 1)) / std::abs(ref.stress(0, 1)),
                   std::abs(st.mu - ref.mu) / (ref.mu - p.mu0), std::abs(st.eta - ref.eta) / (eta - ref.eta), 0.0});
  }
  for (std::size_t q = 0; q < 3; ++q) {  // shear stress; mu and eta relative to their change
    CAPTURE(q);
    for (std::size_t k = 0; k < err.size(); ++k) CAPTURE(err[k][q]);
    for (std::size_t k = 1; k < err.size(); ++k) CHECK(err[k][q] < err[k - 1][q]);
    CHECK(err[2][q] / err[3][q] > 11.0 / 1.5);
    CHECK(err[2][q] / err[3][q] < 11.0 * 1.5);
    CHECK(err[3][q] < 1e-2);
  }
}

TEST_CASE("Duvaut-Lions elastic unload: at any T_R an unload from a relaxed state is the elastic response") {
  // Compact past the yield onset, hold until the overstress has relaxed (100 T_R), then unload
  // by 1e-4 in x: the stress change is the elastic one at the state's moduli, eta does not move.
  for (const double TR : {0.0, 1e-13, 1e-10, 1e-8}) {
    CAPTURE(TR);
    const Params p = text_reading(TR);
    const AnandGu law(p, kEta0);
    auto s = law.initial_state();
    Mat3 D = Mat3::Zero();
    D(0, 0) = -2e6;
    const double dt = 1e-10;
    for (int k = 0; k < 3000; ++k) s = law.update(s, D, Mat3::Zero(), dt).state;  // ln V/V0 = -0.6
    const double hold = std::max(100 * TR, 1e-9);
    for (int k = 0; k < std::lround(hold / dt); ++k) s = law.update(s, Mat3::Zero(), Mat3::Zero(), dt).state;
    REQUIRE(s.eta > 1.7 * kEta0);  // on the cap at about 100 MPa: the unload stays inside
    const auto m = elastic_moduli(p, s.eta);
    Mat3 U = Mat3::Zero();
    U(0, 0) = 1e3;  // 1e-4 over 1e-7 s in 1000 steps
    auto u = s;
    for (int k = 0; k < 1000; ++k) u = law.update(u, U, Mat3::Zero(), dt).state;
    CHECK(u.eta == s.eta);
    CHECK(u.active == AnandGu::elastic);
    CHECK(u.stress(0, 0) - s.stress(0, 0) == doctest::Approx((m.lambda + 2 * m.G) * 1e-4).epsilon(1e-9));
    CHECK(u.stress(1, 1) - s.stress(1, 1) == doctest::Approx(m.lambda * 1e-4).epsilon(1e-9));
  }
}

TEST_CASE("Duvaut-Lions relaxation: a held strain's overstress decays as (1 + dt/T_R)^-n, which tends to exp(-t/T_R)") {
  // Perfect plasticity (b = 0, mu0 = mu_cv: no friction evolution, no dilatancy), eta = 0.9 under
  // -200 MPa (cap inactive): the projection Tbar of any stress on the segment from Tbar along the
  // return direction is Tbar itself, so under a held strain the overstress T - Tbar shrinks by
  // 1/(1 + dt/T_R) each step (eq. 28, backward Euler), exactly. As dt -> 0 at fixed t this tends
  // to the solution of eq. 27, exp(-t/T_R), with the error (t dt / 2 T_R^2) exp(-t/T_R).
  Params p = text_reading(1e-7);
  p.b = 0.0;
  const double TR = p.relaxation_time, eta = 0.9, p0 = 200e6;
  const AnandGu law(p, eta);
  AnandGu::State s0 = law.initial_state();
  s0.stress = -p0 * Mat3::Identity();
  // The jump: a strain of 2e-3 (x: -1e-3, y: +1e-3) in one step of T_R/1e6 (w = 1e-6: stays at
  // the trial up to 1e-6 of the overstress).
  Mat3 D = Mat3::Zero();
  D(0, 0) = -1e-3 / (TR * 1e-6);
  D(1, 1) = -D(0, 0);
  const AnandGu::State jumped = law.update(s0, D, Mat3::Zero(), TR * 1e-6).state;
  const auto tbar = [&](const AnandGu::State& s) {
    const auto r = law.return_map({s.stress(1, 1), s.stress(2, 2), s.stress(0, 0)}, s.mu, s.eta);
    CHECK(r.active == AnandGu::main_plane);
    return r.s[0] - r.s[2];  // the projection's principal difference, s_yy - s_xx
  };
  const double q_bar = tbar(jumped);
  const double over0 = (jumped.stress(1, 1) - jumped.stress(0, 0)) - q_bar;
  REQUIRE(over0 > 0.5 * q_bar);
  for (const double ratio : {1.0, 0.1, 0.01}) {
    CAPTURE(ratio);
    const double dt = ratio * TR;
    const long n = std::lround(TR / dt);  // hold for t = T_R
    auto s = jumped;
    for (long k = 1; k <= n; ++k) {
      s = law.update(s, Mat3::Zero(), Mat3::Zero(), dt).state;
      const double over = (s.stress(1, 1) - s.stress(0, 0)) - q_bar;
      CHECK(over / over0 == doctest::Approx(std::pow(1.0 + ratio, -static_cast<double>(k))).epsilon(1e-9));
    }
    CHECK(tbar(s) == doctest::Approx(q_bar).epsilon(1e-12));  // the projection stood still
    CHECK(s.eta == jumped.eta);
    CHECK(s.mu == jumped.mu);
    const double over = (s.stress(1, 1) - s.stress(0, 0)) - q_bar;
    // Against the closed form exp(-1), within the stated first-order error (1/2) ratio e^-1 (+1%).
    CHECK(std::abs(over / over0 - std::exp(-1.0)) <= 1.01 * 0.5 * ratio * std::exp(-1.0));
  }
}
