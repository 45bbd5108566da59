// Johnson-Cook against hand-computed flow stresses of a published set, the rate factor, and
// adiabatic heating by the plastic work.
#include <doctest/doctest.h>

#include <cmath>

#include "../case_text.hpp"
#include "gransph/io/case_file.hpp"
#include "gransph/materials/johnson_cook.hpp"
#include "gransph/materials/point_driver.hpp"

using namespace gransph;
using namespace gransph::materials;

namespace {
/// OFHC copper of Johnson & Cook (1985): A = 90 MPa, B = 292 MPa, n = 0.31, C = 0.025, m = 1.09,
/// T_melt = 1356 K, rho = 8960 kg/m^3, c_p = 383 J/(kg K) (JohnsonCook::Params' defaults), with
/// T_room = 294 K, epsdot0 = 1/s, E = 124 GPa, nu = 0.34.
JohnsonCook::Params ofhc() {
  JohnsonCook::Params p;
  p.density = 8960.0;
  p.youngs_modulus = 124e9;
  p.poisson_ratio = 0.34;
  p.a = 90e6;
  p.b = 292e6;
  p.n = 0.31;
  p.c = 0.025;
  p.reference_strain_rate = 1.0;
  p.m = 1.09;
  p.room_temperature = 294.0;
  p.melting_temperature = 1356.0;
  p.taylor_quinney = 0.9;
  p.specific_heat = 383.0;
  p.initial_temperature = 294.0;
  return p;
}

io::Case read_text(const std::string& text) { return testing::read_case_text("johnson_cook.toml", text); }

const std::string kCaseHead =
    "[simulation]\nend_time = 1e-6\ncfl = 0.3\n[sph]\nkernel = \"cubic_spline\"\nh_over_dx = 1.5\n";
const std::string kCaseBody =
    "[[bodies]]\nname = \"b\"\nmaterial = \"m\"\ndx = 1e-3\n"
    "geometry = { shape = \"disc\", center = [0.0, 0.0], radius = 0.005 }\n";

double q_of(const Mat3& s) {
  const double a = s(0, 0) - s(1, 1), b = s(1, 1) - s(2, 2), c = s(2, 2) - s(0, 0);
  return std::sqrt(0.5 * (a * a + b * b + c * c) + 3.0 * (s(0, 1) * s(0, 1) + s(1, 2) * s(1, 2) + s(0, 2) * s(0, 2)));
}
}  // namespace

TEST_CASE("Johnson-Cook flow stress of OFHC copper (Johnson & Cook 1985), hand-computed (1e-6)") {
  const JohnsonCook cu(ofhc());
  // eps_p = 0.1, 294 K, 1/s: 0.1^0.31 = 0.4897788, B x = 143.01542 MPa; + A = 233.01542 MPa.
  CHECK(cu.flow_stress(0.1, 294.0, 1.0) == doctest::Approx(233.01542e6).epsilon(1e-6));
  // eps_p = 0.5, 294 K, 1e3/s: 0.5^0.31 = 0.8066418, B x = 235.53939, + A = 325.53939 MPa;
  // 1 + C ln(1000) = 1 + 0.025 x 6.9077553 = 1.1726939; product 381.75806 MPa.
  CHECK(cu.flow_stress(0.5, 294.0, 1e3) == doctest::Approx(381.75806e6).epsilon(1e-6));
  // eps_p = 0.5, 600 K, 1/s: T* = 306/1062 = 0.2881356, ln T* = -1.2443241, x 1.09 = -1.3563133,
  // T*^m = 0.2576088, 1 - T*^m = 0.7423912; 325.53939 x 0.7423912 = 241.67759 MPa.
  CHECK(cu.flow_stress(0.5, 600.0, 1.0) == doctest::Approx(241.67759e6).epsilon(1e-6));
  // Below the reference rate and below room temperature the factors are 1 (epsdot*, T* clipped).
  CHECK(cu.flow_stress(0.5, 294.0, 1e-3) == doctest::Approx(325.53939e6).epsilon(1e-6));
  CHECK(cu.flow_stress(0.5, 200.0, 1.0) == doctest::Approx(325.53939e6).epsilon(1e-6));
  // At and above the melting temperature no strength is left.
  CHECK(cu.flow_stress(0.5, 1356.0, 1.0) == 0.0);
  CHECK(cu.flow_stress(0.5, 2000.0, 1e4) == 0.0);
  // At eps_p = 0: A (times the factors).
  CHECK(cu.flow_stress(0.0, 294.0, 1.0) == doctest::Approx(90e6).epsilon(1e-15));
  // The slope the return uses is the derivative: n B eps_p^(n-1) (1 + C ln epsdot*)(1 - T*^m).
  const auto fl = cu.flow_at(500.0, 1e4);
  for (const double e : {1e-4, 0.01, 0.3}) {
    const double h = 1e-4 * e;
    CHECK(fl.slope(e) == doctest::Approx((fl.stress(e + h) - fl.stress(e - h)) / (2 * h)).epsilon(1e-6));
  }
}

TEST_CASE("Johnson-Cook rate jump: the flow stress rises by the factor 1 + C ln(ratio) (1e-9)") {
  // Simple shear (with its spin), no heating (taylor_quinney = 0: T stays at T_room, T* = 0):
  // first quasi-statically (equivalent rate gammadot/sqrt(3) = 0.577/s < epsdot0: factor 1), then
  // at gammadot = sqrt(3) x 1e3/s (ratio 1e3). After yield q = A + B eps_p^n, after the jump and
  // the elastic reloading q = (A + B eps_p^n)(1 + C ln 1e3) = 1.1726939 (A + B eps_p^n).
  auto p = ofhc();
  p.taylor_quinney = 0.0;
  const JohnsonCook cu(p);
  auto s = cu.initial_state();
  auto shear = [](double gd, Mat3& D, Mat3& W) {
    D = Mat3::Zero();
    W = Mat3::Zero();
    D(0, 1) = D(1, 0) = 0.5 * gd;
    W(0, 1) = 0.5 * gd;
    W(1, 0) = -0.5 * gd;
  };
  auto static_flow = [&](double ep) { return 90e6 + 292e6 * std::pow(ep, 0.31); };
  Mat3 D, W;
  shear(1.0, D, W);
  int plastic = 0;
  for (int k = 0; k < 200; ++k) {  // gamma = 0.02
    const auto n = cu.update(s, D, W, 1e-4).state;
    if (n.plastic_strain > s.plastic_strain) {
      ++plastic;
      CHECK(q_of(n.stress) / static_flow(n.plastic_strain) == doctest::Approx(1.0).epsilon(1e-9));
    }
    s = n;
  }
  CHECK(plastic > 150);
  const double factor = 1.0 + 0.025 * std::log(1e3);
  shear(std::sqrt(3.0) * 1e3, D, W);
  int elastic = 0;
  plastic = 0;
  for (int k = 0; k < 1000; ++k) {  // gamma = 0.017 more
    const auto n = cu.update(s, D, W, 1e-8).state;
    if (n.plastic_strain > s.plastic_strain) {
      ++plastic;
      CHECK(q_of(n.stress) / static_flow(n.plastic_strain) == doctest::Approx(factor).epsilon(1e-9));
    } else {
      ++elastic;  // the reloading to the raised flow stress
    }
    s = n;
  }
  CHECK(elastic > 0);
  CHECK(plastic > 900);
  CHECK(s.temperature == 294.0);
}

TEST_CASE("Johnson-Cook adiabatic heating under uniaxial stress: dT = taylor_quinney W_p/(rho c_p) (1e-6)") {
  // The triaxial path with confining_stress = 0 (uniaxial stress), compression at 0.5/s (below
  // epsdot0: no rate factor) to eps = -0.2. In uniaxial stress d eps_p = |d eps - d sigma/E|, and
  // the plastic work of a step, per unit mass, is |sigma_{n+1}| d eps_p / rho_{n+1} (the
  // implicit step's quadrature: the return puts the stress on the yield surface at the step's
  // end); the temperature must rise by taylor_quinney/c_p times its sum. Thermal softening: the
  // stress is (A + B eps_p^n)(1 - T*^m), T* of the start-of-step temperature, below the
  // isothermal flow stress.
  const auto p = ofhc();
  const JohnsonCook cu(p);
  PathSegment seg;
  seg.kind = PathKind::triaxial;
  seg.rate = -0.5;
  seg.duration = 0.4;
  seg.confining_stress = 0.0;
  const auto rows = drive(cu, cu.initial_state(), p.density, 0.0, {seg}, {2e-4, 1, 1e-10});  // 2000 steps
  REQUIRE(rows.size() == 2001);
  double heat = 0.0, work = 0.0, eps_p = 0.0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const auto &a = rows[i - 1], &b = rows[i];
    const double deps = seg.rate * (b.time - a.time);
    const double deps_p = std::abs(deps - (b.stress(0, 0) - a.stress(0, 0)) / p.youngs_modulus);
    const double w = std::abs(b.stress(0, 0)) * (b.state[0] > a.state[0] ? deps_p : 0.0) / b.density;
    if (b.state[0] > a.state[0]) eps_p += deps_p;
    work += w;
    heat += p.taylor_quinney * w / p.specific_heat;
  }
  const auto& last = rows.back();
  const auto& prev = rows[rows.size() - 2];
  const double rise = last.state[1] - 294.0;
  MESSAGE("JC copper, uniaxial stress to 20%: eps_p = ", last.state[0], ", plastic work ", work, " J/kg, dT = ", rise,
          " K (relative difference from taylor_quinney W_p/c_p: ", rise / heat - 1, ")");
  CHECK(rise > 5.0);
  CHECK(rise == doctest::Approx(heat).epsilon(1e-6));
  // The plastic strain is the sum of the same increments.
  CHECK(last.state[0] == doctest::Approx(eps_p).epsilon(1e-6));
  const double ts = (prev.state[1] - 294.0) / (1356.0 - 294.0);
  const double isothermal = 90e6 + 292e6 * std::pow(last.state[0], 0.31);
  CHECK(-last.stress(0, 0) == doctest::Approx(isothermal * (1.0 - std::pow(ts, 1.09))).epsilon(1e-9));
  CHECK(-last.stress(0, 0) < isothermal * (1.0 - 1e-3));
}

TEST_CASE("Johnson-Cook through the case reader: the shipped 4340 steel, the EOS optional, bad keys named") {
  const std::string path = std::string(GRANSPH_SOURCE_DIR) + "/cases/materials/steel_4340_johnson_cook.toml";
  const auto c = read_text(kCaseHead + "[[materials]]\nname = \"m\"\nfile = \"" + path + "\"\n" + kCaseBody);
  const auto& st = std::get<JohnsonCook>(c.materials[0].law);
  CHECK(c.materials[0].model_name() == std::string("johnson_cook"));
  CHECK(st.params().a == 792e6);
  CHECK(st.params().melting_temperature == 1793.0);
  CHECK(!st.params().eos.has_value());
  // 0.1^0.26 = 0.5495409, x 510 = 280.26585 MPa, + 792 = 1072.26585 MPa.
  CHECK(st.flow_stress(0.1, 294.0, 1.0) == doctest::Approx(1072.26585e6).epsilon(1e-6));
  // No EOS: the bulk modulus E/(3(1 - 2 nu)) = 200 GPa/1.26 = 158.730 GPa.
  CHECK(st.bulk_modulus() == doctest::Approx(158.730e9).epsilon(1e-5));
  // An [eos] table is read as for zerilli_armstrong.
  const std::string inline_jc =
      "[[materials]]\nname = \"m\"\nmodel = \"johnson_cook\"\ndensity = 8960.0\nyoungs_modulus = 124e9\n"
      "poisson_ratio = 0.34\na = 90e6\nb = 292e6\nn = 0.31\nc = 0.025\nreference_strain_rate = 1.0\nm = 1.09\n"
      "room_temperature = 294.0\nmelting_temperature = 1356.0\ntaylor_quinney = 0.9\nspecific_heat = 383.0\n"
      "initial_temperature = 294.0\n";
  const auto c2 = read_text(kCaseHead + inline_jc +
                            "eos = { model = \"mie_gruneisen\", sound_speed = 3940.0, s1 = 1.489, s2 = 0.0, s3 = 0.0, "
                            "gamma0 = 2.02, a = 0.47 }\n" +
                            kCaseBody);
  const auto& cu = std::get<JohnsonCook>(c2.materials[0].law);
  REQUIRE(cu.params().eos.has_value());
  CHECK(cu.params().eos->c == 3940.0);
  CHECK(cu.params().eos->rho0 == 8960.0);
  CHECK_THROWS_WITH(read_text(kCaseHead + inline_jc + "bb = 1.0\n" + kCaseBody), doctest::Contains("unknown key"));
  std::string no_m = inline_jc;
  no_m.erase(no_m.find("m = 1.09\n"), 9);
  CHECK_THROWS_WITH(read_text(kCaseHead + no_m + kCaseBody), doctest::Contains("key 'materials[0].m': missing"));
  // Range errors name the key.
  auto p = ofhc();
  p.melting_temperature = 290.0;
  CHECK_THROWS_WITH_AS(JohnsonCook{p}, doctest::Contains("melting_temperature"), std::invalid_argument);
  p = ofhc();
  p.n = 0.0;
  CHECK_THROWS_WITH_AS(JohnsonCook{p}, doctest::Contains("n = 0"), std::invalid_argument);
  p = ofhc();
  p.taylor_quinney = 1.5;
  CHECK_THROWS_WITH_AS(JohnsonCook{p}, doctest::Contains("taylor_quinney"), std::invalid_argument);
  p = ofhc();
  p.a = 0.0;
  CHECK_THROWS_WITH_AS(JohnsonCook{p}, doctest::Contains("a = 0"), std::invalid_argument);
}
