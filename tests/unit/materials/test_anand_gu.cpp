// The Anand-Gu return mapping: admissibility over random trial states covering every active set,
// hydrostatic and uniaxial-strain compaction on the cap, Duvaut-Lions limits.
#include <doctest/doctest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <numbers>
#include <random>

#include "gransph/core/tensor.hpp"
#include "gransph/materials/anand_gu.hpp"
#include "gransph/materials/point_driver.hpp"

using namespace gransph;
using namespace gransph::materials;
using namespace gransph::materials::anand_gu;

namespace {
// Table 3 with mu0 = mu_cv (as the shipped sets) and no rate dependence.
Params rate_independent() {
  Params p;
  p.relaxation_time = 0.0;
  return p;
}
}  // namespace

TEST_CASE("Anand-Gu return mapping: admissible over thousands of random trials, every active set reached") {
  const Params p = rate_independent();
  const AnandGu law(p, 0.8);
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::map<int, int> seen;
  int plastic = 0;
  for (int k = 0; k < 4000; ++k) {
    // Friction near its saturation value mu_s(eta), where eqs. 9-11 keep it: far above mu_s the
    // softening h(mu) is so steep that a single step would drive mu through mu_s.
    const double eta = 0.45 + 0.5 * u(rng), mu = saturation_friction(p, eta) * (0.6 + 0.8 * u(rng));
    const double pc = cap_pressure(p, eta), c = cohesion(p, eta);
    // Trials as an explicit step makes them: a state near the yield surfaces plus an elastic
    // increment of up to 2e-3 strain. The mean runs from beyond the cap to beyond the tension
    // limit; the deviator reaches past the distortion surface at that mean; one trial in four
    // has s1 = s2 and one in four s2 = s3 (edges).
    const double top = -tension_limit(p, mu, c);
    const double mean = top - (1.3 * pc + top) * u(rng) + 0.05 * (pc + 1e6) * (u(rng) - 0.5);
    const double reach = 2.0 * (c + p.s_star * std::tanh(mu * std::max(-mean, 0.0) / p.s_star)) + 0.2 * pc;
    const double E = elastic_moduli(p, eta).E;
    const double kick = 2e-3 * E * u(rng);
    std::array<double, 3> s{mean + reach * u(rng), mean + reach * (u(rng) - 0.5), mean - reach * u(rng)};
    for (auto& v : s) v += kick * (u(rng) - 0.5);
    const int mode = k % 4;
    if (mode == 1) s[1] = s[0];
    if (mode == 2) s[1] = s[2];
    std::sort(s.begin(), s.end(), std::greater<>());
    const double f1 = distortion(p, s, mu, c, Corner::none).phi1;
    const double f2 = anand_gu::cap(p, s, eta).phi2;
    if (f1 <= 0 && !(f2 > 0) && (s[0] + s[1] + s[2]) / 3 <= -tension_limit(p, mu, c)) continue;
    ++plastic;
    AnandGu::Return r;
    REQUIRE_NOTHROW(r = law.return_map(s, mu, eta));
    ++seen[r.active];
    const double S = std::max({std::abs(s[0]), std::abs(s[2]), p.s_star});
    CHECK(distortion(p, r.s, r.mu, cohesion(p, r.eta), Corner::none).phi1 <= 1e-8 * S);
    const double g2 = anand_gu::cap(p, r.s, r.eta).phi2;
    CHECK((!std::isfinite(g2) || g2 <= 1e-8 * S));
    CHECK(r.dgamma1 >= -1e-14);
    CHECK(r.dgamma2 >= -1e-14);
    CHECK(r.eta > 0.0);
    CHECK(r.eta < 1.0);
  }
  MESSAGE("plastic trials ", plastic, "; main ", seen[AnandGu::main_plane], ", upper edge ", seen[AnandGu::upper_edge],
          ", lower edge ", seen[AnandGu::lower_edge], ", apex ", seen[AnandGu::apex], ", cap ", seen[AnandGu::cap],
          ", main+cap ", seen[AnandGu::main_plane_cap], ", edges+cap ",
          seen[AnandGu::upper_edge_cap] + seen[AnandGu::lower_edge_cap], ", split ", seen[AnandGu::cap_cone_split]);
  for (const auto a : {AnandGu::main_plane, AnandGu::upper_edge, AnandGu::lower_edge, AnandGu::apex, AnandGu::cap,
                       AnandGu::main_plane_cap})
    CHECK(seen[a] > 0);
}

namespace {
/// The return of `trial` from (mu_n, eta_n) checked to be the apex: no throw, s1 = s2 = s3 =
/// -p0(mu, c(eta)) (eq. 26), and eta = eta_n exp(-(mean_trial - apex)/K) at the moduli of eta_n
/// (eq. 25: the whole plastic volume change).
AnandGu::Return apex_return_checked(const Params& p, double eta0, const std::array<double, 3>& trial, double mu_n,
                                    double eta_n) {
  const AnandGu law(p, eta0);
  AnandGu::Return r;
  REQUIRE_NOTHROW(r = law.return_map(trial, mu_n, eta_n));
  CHECK(r.active == AnandGu::apex);
  const double apex = -tension_limit(p, r.mu, cohesion(p, r.eta));
  for (const double si : r.s) CHECK(si == doctest::Approx(apex).epsilon(1e-12));
  const double mean = (trial[0] + trial[1] + trial[2]) / 3.0;
  CHECK(r.eta == doctest::Approx(eta_n * std::exp(-(mean - apex) / elastic_moduli(p, eta_n).K)).epsilon(1e-14));
  return r;
}
}  // namespace

TEST_CASE("Anand-Gu tension apex: a hydrostatic trial beyond the limit returns to the apex without slip") {
  // Equal principal stresses a: the trial's mean (3a)/3 is not always a (here 6e-8 Pa off; 16% of
  // random a in [1e5, 1e9] Pa), and the uniform round-off "deviator" left no plane combination,
  // so the return threw (found with gransph point: hydrostatic compaction to eta = 0.89, then
  // hydrostatic expansion into tension). Every such trial must reach the apex, no slip, mu kept.
  const Params p = rate_independent();
  for (const double a : {470683293.58508313, 5.5e7, 3.3e7, 2.2e8}) {  // the limit: 12.07 MPa
    CAPTURE(a);
    const std::array<double, 3> trial{a, a, a};
    const AnandGu::Return r = apex_return_checked(p, 0.378, trial, 0.5, 0.89309241880012447);
    CHECK(r.dgamma1 == 0.0);
    CHECK(r.mu == 0.5);
  }
}

TEST_CASE("Anand-Gu tension apex: the slip that removes the deviator hardens mu and moves the apex (eqs. 9-10, 26)") {
  // A trial of the SS-9402 plate impact with mu(0) = 0.3 < mu_s (step 5441, particle 65), whose mean
  // lies 97 Pa below the apex at mu_n: with isochoric flow (h_beta = 0) no plane set is a solution
  // (the hardening moves the apex below the trial's mean), and the apex at mu_n would need a
  // compaction no flow gives. Before the slip was resolved at the apex, the return threw.
  Params p = rate_independent();
  p.mu_cv = 0.5;
  p.h_beta = 0.0;
  p.mu0 = 0.3;
  const std::array<double, 3> trial{3454497.9408389465, 677152.19658559863, -2100314.9057950662};
  const double mu_n = 0.44121785011710996, eta_n = 0.48422174077577856;
  const AnandGu::Return r = apex_return_checked(p, 0.378, trial, mu_n, eta_n);
  const Moduli m = elastic_moduli(p, eta_n);
  const double mean = (trial[0] + trial[1] + trial[2]) / 3.0;
  // With beta = 0 every plane's flow is (e_a - e_b)/sqrt(2): the least slip removing the deviator
  // (d1, d2, d3) is sqrt(2) max(d1, -d3) / (2G).
  CHECK(r.dgamma1 ==
        doctest::Approx(std::sqrt(2.0) * std::max(trial[0] - mean, mean - trial[2]) / (2.0 * m.G)).epsilon(1e-12));
  // eqs. 9-10, implicit: mu = mu_n + dgamma1 h(mu, eta), and it hardened.
  CHECK(r.mu > mu_n);
  CHECK(r.mu == doctest::Approx(mu_n + r.dgamma1 * friction_hardening(p, r.mu, r.eta)).epsilon(1e-13));
  // The same trial from a friction above mu_s(eta) = 0.513: the slip softens mu towards mu_s
  // (eq. 10's h < 0), and the implicit relation holds from that side too (the apex's root finder
  // approaches the root from mu_n's side, hardening or softening).
  const double mu_hi = 0.6;
  const AnandGu::Return soft = apex_return_checked(p, 0.378, trial, mu_hi, eta_n);
  CHECK(soft.dgamma1 > 0.0);
  CHECK(soft.mu < mu_hi);
  CHECK(soft.mu > saturation_friction(p, soft.eta));
  CHECK(soft.mu == doctest::Approx(mu_hi + soft.dgamma1 * friction_hardening(p, soft.mu, soft.eta)).epsilon(1e-13));
}

TEST_CASE(
    "Anand-Gu tension apex: a trial beyond the limit with dilatant flow returns to the apex, the cut-off capping the "
    "volume") {
  // SiC (text reading, cases/materials/sic_text_mu_cv.toml) at eta = 0.816, mu = 0.535 > mu_cv: a
  // trial of the 25 um cylinder (step 16551, particle 14471) with all three stresses tensile. The
  // dilatant planes' flow that removes its deviator would dilate more than (mean - apex)/K; the
  // cut-off caps it. Requiring the cut-off's own share to be >= 0 left this trial without a return.
  Params p = rate_independent();
  p.solid_density = 3210.0;
  p.dense_youngs_modulus = 415e9;
  p.dense_poisson_ratio = 0.16;
  p.mu_cv = 0.5;
  p.mu0 = 0.5;
  const std::array<double, 3> trial{10863407.222997557, 7606092.0748971924, 4917225.3515346497};
  const double mu_n = 0.53528569490965017, eta_n = 0.81560320206642389;
  const AnandGu::Return r = apex_return_checked(p, 0.85, trial, mu_n, eta_n);
  CHECK((trial[0] + trial[1] + trial[2]) / 3.0 > r.s[0]);  // a dilation: eta falls by eq. 25
  CHECK(r.eta < eta_n);
}

TEST_CASE("Anand-Gu hydrostatic compaction: the pressure follows the cap apex p_c(eta)") {
  const Params p = rate_independent();
  const AnandGu law(p, 0.378);
  PathSegment seg;
  seg.kind = PathKind::hydrostatic;
  seg.rate = -1e3;      // 1/s per axis
  seg.duration = 2e-4;  // ln(V) = -0.6: eta to about 0.69
  const auto rows = drive(law, law.initial_state(), 3970 * 0.378, 0.0, {seg}, {1e-7, 50, 1e-10});
  double eta_prev = 0.0;
  int checked = 0;
  for (const auto& r : rows) {
    const double eta = r.state[0];
    CHECK(eta >= eta_prev);
    eta_prev = eta;
    if (static_cast<int>(r.state[5]) == AnandGu::cap) {
      CHECK(pressure(r.stress) == doctest::Approx(cap_pressure(p, eta)).epsilon(1e-6));
      ++checked;
    }
  }
  CHECK(checked > 20);
  CHECK(eta_prev > 0.6);
}

TEST_CASE("Anand-Gu uniaxial-strain compaction from eta0 = 0.378: eta rises monotonically on the cap") {
  const Params p = rate_independent();
  const AnandGu law(p, 0.378);
  PathSegment seg;
  seg.kind = PathKind::uniaxial_strain;
  seg.rate = -1e3;
  seg.duration = 5e-4;
  const auto rows = drive(law, law.initial_state(), 3970 * 0.378, 0.0, {seg}, {1e-7, 100, 1e-10});
  double eta_prev = 0.0;
  int on_cap = 0;
  for (const auto& r : rows) {
    CHECK(r.state[0] >= eta_prev - 1e-15);
    eta_prev = r.state[0];
    const int a = static_cast<int>(r.state[5]);
    if (a == AnandGu::cap || a == AnandGu::main_plane_cap || a == AnandGu::upper_edge_cap ||
        a == AnandGu::lower_edge_cap) {
      CHECK(std::abs(r.state[7]) <= 1e-7 * cap_pressure(p, r.state[0]));  // phi2 = 0
      ++on_cap;
    }
  }
  CHECK(on_cap > 20);
  CHECK(eta_prev > 0.6);
}

TEST_CASE("Duvaut-Lions limits: T_R -> inf is elastic, T_R = 0 rate independent") {
  Params p = rate_independent();
  PathSegment load;
  load.kind = PathKind::uniaxial_strain;
  load.rate = -1e3;
  load.duration = 2e-4;
  auto final_stress = [&](double TR) {
    Params q = p;
    q.relaxation_time = TR;
    const AnandGu law(q, 0.6);
    return drive(law, law.initial_state(), 3970 * 0.6, 0.0, {load}, {1e-7, 2000, 1e-10}).back().stress;
  };
  // Elastic reference: the trial path with eta fixed.
  const auto m = elastic_moduli(p, 0.6);
  const double eps = -0.2;  // rate * duration
  const Mat3 sig_inf = final_stress(1e6);
  CHECK(sig_inf(0, 0) == doctest::Approx((m.K + 4 * m.G / 3) * eps).epsilon(1e-4));
  const Mat3 sig_0 = final_stress(0.0), sig_tiny = final_stress(1e-15);
  CHECK((sig_tiny - sig_0).norm() < 1e-6 * sig_0.norm());
  CHECK(std::abs(sig_0(0, 0)) < 0.5 * std::abs(sig_inf(0, 0)));  // plasticity limits the stress
  // The relaxation of a held strain: test_duvaut_lions.cpp.
}

TEST_CASE("Duvaut-Lions: a strain-rate jump raises the flow stress by the closed-form overstress T_R C:D") {
  // Perfect plasticity: mu0 = mu_s = mu_cv (b = 0: no friction evolution, beta = 0: no dilatancy),
  // eta = 0.9 and 200 MPa pre-pressure (cap inactive, p-bar < p_c/2). Under D = diag(d, -d, 0) the
  // flow P of plane (x, y) is D's direction, so the rate-independent projection Tbar is
  // stationary and the backward-Euler Duvaut-Lions (eqs. 27-29) has the steady state
  // T - Tbar = T_R C:D = 2 G T_R D exactly, for any dt: s_xx - s_yy = (q_RI) + 4 G T_R d.
  Params p = rate_independent();
  p.b = 0.0;
  p.relaxation_time = 1e-7;
  const double eta = 0.9, p0 = 200e6;
  const AnandGu law(p, eta);
  const double G = elastic_moduli(p, eta).G;
  auto steady_difference = [&](AnandGu::State st, double d, int steps) {
    Mat3 D = Mat3::Zero();
    D(0, 0) = d;
    D(1, 1) = -d;
    // 30 T_R per segment: the approach to the steady state goes as exp(-t/T_R).
    const double dt = 30.0 * p.relaxation_time / steps;
    for (int k = 0; k < steps; ++k) st = law.update(st, D, Mat3::Zero(), dt).state;
    return std::pair{st, st.stress(0, 0) - st.stress(1, 1)};
  };
  AnandGu::State st0 = law.initial_state();
  st0.stress = -p0 * Mat3::Identity();
  // The rate-independent flow stress of this state: the return of a trial far outside.
  const auto ri = law.return_map({-p0 + 5e8, -p0, -p0 - 5e8}, p.mu0, eta);
  CHECK(ri.active == AnandGu::main_plane);
  const double q_ri = ri.s[0] - ri.s[2];
  const auto [st1, q1] = steady_difference(st0, 1e3, 400);
  const auto [st2, q2] = steady_difference(st1, 1e4, 400);  // the jump: d x 10
  CAPTURE(q_ri);
  CHECK(q1 == doctest::Approx(q_ri + 4 * G * p.relaxation_time * 1e3).epsilon(1e-6));
  CHECK(q2 - q1 == doctest::Approx(4 * G * p.relaxation_time * (1e4 - 1e3)).epsilon(1e-6));
  CHECK(st2.eta == doctest::Approx(eta).epsilon(1e-12));  // no dilatancy: the volume is kept
}

TEST_CASE("Anand-Gu simple shear at constant normal stress after compaction: saturation, mu -> mu_s, dilatancy sign") {
  // Text reading (mu_cv = 0.5), rate independent. Compact in uniaxial strain to eta ~ 0.69, unload
  // the normal stress to -40 MPa in six 10 MPa segments (one jump of 65 MPa would cross the yield
  // onset in a single step), then shear at sigma_yy = -40 MPa.
  Params p = rate_independent();
  p.mu_cv = 0.5;
  auto run = [&](double mu0) {
    Params q = p;
    q.mu0 = mu0;
    const AnandGu law(q, 0.378);
    PathSegment compact;
    compact.kind = PathKind::velocity_gradient;
    compact.duration = 6e-7;
    compact.L(1, 1) = -1e6;
    std::vector<PathSegment> segments{compact};
    PathSegment shear;
    shear.kind = PathKind::simple_shear_constant_normal_stress;
    for (const double target : {-90e6, -80e6, -70e6, -60e6, -50e6, -40e6}) {
      PathSegment unload = shear;
      unload.duration = 1e-8;
      unload.normal_stress = target;
      segments.push_back(unload);
    }
    shear.duration = 2e-6;
    shear.rate = 1e6;  // gamma = 2
    shear.normal_stress = -40e6;
    segments.push_back(shear);
    return drive(law, law.initial_state(), 3970 * 0.378, 0.0, segments, {1e-9, 1, 1e-10});
  };
  // mu0 = mu_cv: beta >= 0 throughout. mu0 = 0.3 < mu_cv: beta < 0 until mu, rising by eq. 10,
  // passes mu_cv on its way to mu_s(eta).
  for (const double mu0 : {0.5, 0.3}) {
    CAPTURE(mu0);
    const auto rows = run(mu0);
    const auto& last = rows.back();
    const double eta = last.state[0], mu = last.state[1];
    CHECK(last.stress(1, 1) == doctest::Approx(-40e6).epsilon(1e-8));
    // Saturation: phi1 = 0 and mu at mu_s(eta) (eq. 11) within 1%.
    CHECK(std::abs(last.state[6]) < 1e-6 * p.s_star);
    CHECK(mu == doctest::Approx(saturation_friction(p, eta)).epsilon(0.01));
    const auto& prev = rows[rows.size() - 101];  // 100 steps earlier: the shear stress has levelled
    CHECK(std::abs(last.stress(0, 1) - prev.stress(0, 1)) < 1e-3 * std::abs(last.stress(0, 1)));
    // Dilatancy, eqs. 14 and 25: in every step of distortion flow alone, eta falls (dilation)
    // when beta > 0 and rises (contraction) when beta < 0.
    int dilating = 0, contracting = 0;
    for (std::size_t k = 1; k < rows.size(); ++k) {
      const int a = static_cast<int>(rows[k].state[5]);
      if (a != AnandGu::main_plane && a != AnandGu::upper_edge && a != AnandGu::lower_edge) continue;
      const double beta = dilatancy(p, 0.5 * (rows[k].state[1] + rows[k - 1].state[1]));
      const double deta = rows[k].state[0] - rows[k - 1].state[0];
      if (std::abs(beta) < 1e-3) continue;  // mu crossing mu_cv within the step
      CHECK(deta * beta < 0.0);
      (beta > 0 ? dilating : contracting) += 1;
    }
    CHECK(dilating > 100);
    if (mu0 < p.mu_cv) CHECK(contracting > 10);
  }
}

TEST_CASE("Anand-Gu objectivity: a rotated path gives the rotated stress; a rigid spin keeps the invariants") {
  const Params p = rate_independent();
  const AnandGu law(p, 0.378);
  const double th = 0.5236;  // 30 degrees
  Mat3 Q = Mat3::Identity();
  Q.topLeftCorner<2, 2>() << std::cos(th), -std::sin(th), std::sin(th), std::cos(th);
  PathSegment a;
  a.kind = PathKind::velocity_gradient;
  a.duration = 4e-7;
  a.L << -1e6, 3e5, 0, 1e5, -2e5, 0, 0, 0, 0;  // compaction with shear
  PathSegment b = a;
  b.L = Q * a.L * Q.transpose();
  const auto ra = drive(law, law.initial_state(), 3970 * 0.378, 0.0, {a}, {1e-9, 400, 1e-10}).back();
  const auto rb = drive(law, law.initial_state(), 3970 * 0.378, 0.0, {b}, {1e-9, 400, 1e-10}).back();
  CHECK((rb.stress - Q * ra.stress * Q.transpose()).norm() < 1e-8 * ra.stress.norm());
  CHECK(rb.state[0] == doctest::Approx(ra.state[0]).epsilon(1e-10));  // eta
  // A quarter-turn rigid spin of the compacted state: invariants and internal variables unchanged.
  PathSegment spin;
  spin.kind = PathKind::velocity_gradient;
  spin.duration = 0.5 * std::numbers::pi / 1e4;
  spin.L(0, 1) = -1e4;
  spin.L(1, 0) = 1e4;
  const auto rows = drive(law, law.initial_state(), 3970 * 0.378, 0.0, {a, spin}, {1e-8, 1000000, 1e-10});
  const auto before = drive(law, law.initial_state(), 3970 * 0.378, 0.0, {a}, {1e-8, 1000000, 1e-10}).back();
  const auto& after = rows.back();
  Eigen::SelfAdjointEigenSolver<Mat3> e0(before.stress), e1(after.stress);
  CHECK((e1.eigenvalues() - e0.eigenvalues()).norm() < 1e-9 * e0.eigenvalues().norm());
  CHECK(after.state[0] == doctest::Approx(before.state[0]).epsilon(1e-12));
  CHECK(after.state[1] == doctest::Approx(before.state[1]).epsilon(1e-12));
}
