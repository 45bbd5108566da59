// SPH operators on particle sets: the corrected velocity gradient reproduces a linear field
// exactly, continuity gives drho/dt = -rho div v in the interior, the momentum sum conserves
// linear momentum, and the artificial stress acts only on tensile principal stresses.
#include <doctest/doctest.h>

#include <numbers>
#include <random>

#include "gransph/neighbors/neighbor_list.hpp"
#include "gransph/particles/geometry.hpp"
#include "gransph/sph/passes.hpp"

using namespace gransph;

namespace {

struct Patch {
  particles::ParticleSet p;
  neighbors::NeighborList nl;
  sph::Prepared pre;
  sph::Settings s;
};

// A disc on a jittered polar lattice (irregular spacing, a free surface all round its rim), or
// without jitter a square-lattice rectangle.
Patch make_patch(const MatD& L, const Vec& v0, bool irregular = true) {
  Patch t;
  const double dx = 1e-3;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  const auto pts = irregular ? particles::fill(particles::Disc{Vec(0.01, -0.02), 0.012}, dx, particles::Lattice::polar)
                             : particles::fill(particles::Rectangle{Vec(-0.01, -0.03), Vec(0.03, -0.01)}, dx,
                                               particles::Lattice::square);
  for (const auto& q : pts) {
    const Vec x = irregular ? Vec(q.x + dx * Vec(u(rng), u(rng))) : q.x;
    const Index i = t.p.add(x, 7800 * q.area, 7800, 1.5 * dx, 0, 0, 0);
    t.p.v[i] = v0 + L * x;
  }
  t.nl = neighbors::build_kdtree(t.p, {2.0, 0.1 * dx});
  const auto n = static_cast<std::size_t>(t.p.size());
  t.pre.A.assign(n, {});
  t.pre.R.assign(n, {});
  t.pre.c.assign(n, 5000.0);
  return t;
}

/// A patch with a linear velocity field, random stresses (as sigma/rho^2 and the artificial stress),
/// artificial stress and XSPH on, and lists with the given skin.
Patch stressed_patch(double skin_over_dx) {
  MatD L;
  L << -300.0, 40.0, 10.0, 200.0;
  Patch t = make_patch(L, Vec(1.0, 2.0));
  t.nl = neighbors::build_kdtree(t.p, {2.0, skin_over_dx * 1e-3});
  t.s.art_stress_epsilon = 0.3;
  t.s.xsph_epsilon = 0.5;
  std::mt19937_64 rng(11);
  std::normal_distribution<double> nrm(0.0, 1e8);
  for (Index i = 0; i < t.p.size(); ++i) {
    Mat3 s;
    s << nrm(rng), nrm(rng), 0, 0, nrm(rng), 0, 0, 0, nrm(rng);
    s(1, 0) = s(0, 1);
    t.p.stress[i] = s;
    const sph::SymD s2 = sph::SymD::from(s);
    t.pre.A[i] = s2 * (1.0 / (t.p.rho[i] * t.p.rho[i]));
    t.pre.R[i] = sph::artificial_stress(s2, t.p.rho[i], 0.3);
  }
  return t;
}

}  // namespace

TEST_CASE("corrected velocity gradient reproduces a linear field exactly, surface included") {
  MatD L;
  L << 120.0, -35.0, 60.0, -80.0;  // 1/s
  for (const bool wendland : {false, true}) {
    Patch t = make_patch(L, Vec(3.0, -1.0));
    if (wendland) t.s.kernel = kernels::WendlandC2{};
    sph::KinematicRates k;
    sph::kinematics_pass(t.p, t.nl, t.s, k);
    double worst = 0;
    for (Index i = 0; i < t.p.n_real; ++i) worst = std::max(worst, (k.L[i] - L).norm() / L.norm());
    CHECK(worst < 1e-10);
    // Without the correction the rim is wrong by tens of percent: the correction is doing the work.
    t.s.correct_gradient = false;
    sph::kinematics_pass(t.p, t.nl, t.s, k);
    double worst_raw = 0;
    for (Index i = 0; i < t.p.n_real; ++i) worst_raw = std::max(worst_raw, (k.L[i] - L).norm() / L.norm());
    CHECK(worst_raw > 0.1);
  }
}

TEST_CASE("continuity: drho/dt = -rho div v for a uniform dilatation, away from the surface") {
  MatD L = MatD::Identity() * 50.0;  // div v = 100 /s
  Patch t = make_patch(L, Vec::Zero(), false);
  sph::KinematicRates k;
  sph::kinematics_pass(t.p, t.nl, t.s, k);
  int checked = 0;
  for (Index i = 0; i < t.p.n_real; ++i) {
    if ((t.p.x[i] - Vec(0.01, -0.02)).lpNorm<Eigen::Infinity>() > 0.0065) continue;  // > 2h from the edge
    // Square lattice, cubic spline, h = 1.5 dx: sum_j V_j (x_j - x_i) (x) grad W = 1.0067 I, so
    // the uncorrected divergence is within 1% (the corrected gradient is exact: test above).
    CHECK(k.drho[i] == doctest::Approx(-7800 * 100.0).epsilon(1e-2));
    ++checked;
  }
  CHECK(checked > 100);
}

TEST_CASE("momentum sum with stress, viscosity and artificial stress conserves linear momentum") {
  Patch t = stressed_patch(0.1);
  sph::ForceRates f;
  std::vector<Vec> a(static_cast<std::size_t>(t.p.n_real));
  sph::force_pass(t.p, t.nl, t.s, t.pre, f, a);
  Vec P = Vec::Zero();
  double scale = 0;
  for (Index i = 0; i < t.p.n_real; ++i) {
    P += t.p.m[i] * a[i];
    scale += t.p.m[i] * a[i].norm();
  }
  CHECK(P.norm() < 1e-13 * scale);
}

TEST_CASE("artificial stress: -epsilon sigma/rho^2 on tensile principal stresses only") {
  const double rho = 2.0, eps = 0.3;
  // Uniaxial tension along x: R_xx = -eps s/rho^2, the rest zero.
  auto R = sph::artificial_stress({{4.0, 0.0, -1.0}}, rho, eps);
  CHECK(R(0, 0) == doctest::Approx(-eps * 4.0 / 4.0));
  CHECK(R(1, 1) == doctest::Approx(0.0));
  CHECK(R(0, 1) == doctest::Approx(0.0));
  // Pure compression: nothing.
  R = sph::artificial_stress({{-4.0, 0.5, -2.0}}, rho, eps);
  CHECK(R(0, 0) == 0.0);
  CHECK(R(0, 1) == 0.0);
  CHECK(R(1, 1) == 0.0);
  // A rotated tensile state gives the rotated R (frame indifference of the construction).
  const double th = 0.4, c = std::cos(th), sn = std::sin(th), s1 = 3.0, s2 = -1.0;
  const sph::SymD S{{c * c * s1 + sn * sn * s2, c * sn * (s1 - s2), sn * sn * s1 + c * c * s2}};
  R = sph::artificial_stress(S, rho, eps);
  const double r1 = -eps * s1 / (rho * rho);
  CHECK(R(0, 0) == doctest::Approx(c * c * r1));
  CHECK(R(0, 1) == doctest::Approx(c * sn * r1));
  CHECK(R(1, 1) == doctest::Approx(sn * sn * r1));
}

TEST_CASE("force pass: the lists' skin changes nothing, bit for bit (time-step limit included)") {
  // A listed pair beyond the support adds exact zeros; its viscosity mu must not enter mu_max,
  // or the time step would depend on the skin, a cost setting.
  Patch a = stressed_patch(0.0), b = stressed_patch(0.6);  // skin 0 and 0.4 h
  REQUIRE(b.nl.n_pairs() > a.nl.n_pairs() + a.nl.n_pairs() / 4);
  sph::ForceRates fa, fb;
  std::vector<Vec> aa(static_cast<std::size_t>(a.p.n_real)), ab(aa.size());
  sph::force_pass(a.p, a.nl, a.s, a.pre, fa, aa);
  sph::force_pass(b.p, b.nl, b.s, b.pre, fb, ab);
  bool same = true;
  for (Index i = 0; i < a.p.n_real; ++i)
    same =
        same && aa[i] == ab[i] && fa.heat[i] == fb.heat[i] && fa.mu_max[i] == fb.mu_max[i] && fa.xsph[i] == fb.xsph[i];
  CHECK(same);
}

TEST_CASE("force pass equals the per-neighbour sums written out (brute force over all particles)") {
  // An independent evaluation: every j within 2h found by a scan, the cubic spline's gradient
  // written here, and the Monaghan (1992) viscosity and Gray, Monaghan & Swift (2001)
  // artificial stress summed per neighbour as in their papers: dv_i/dt = sum_j m_j [(A_i + A_j)
  // + f^n (R_i + R_j) - Pi_ij I] grad_i W. Tolerance 1e-12 of the sum of the terms' sizes.
  Patch t = stressed_patch(0.1);
  sph::ForceRates f;
  std::vector<Vec> a(static_cast<std::size_t>(t.p.n_real));
  sph::force_pass(t.p, t.nl, t.s, t.pre, f, a);
  const double h = t.p.h[0], dx = h / 1.5;
  const double norm = 10.0 / (7.0 * std::numbers::pi * h * h);
  const auto shape = [](double q) {
    return q < 1 ? 1 - 1.5 * q * q + 0.75 * q * q * q : q < 2 ? 0.25 * std::pow(2 - q, 3) : 0.0;
  };
  const auto dshape = [](double q) { return q < 1 ? -3 * q + 2.25 * q * q : q < 2 ? -0.75 * (2 - q) * (2 - q) : 0.0; };
  const double w_dp = shape(dx / h);
  double worst = 0;
  for (Index i = 0; i < t.p.n_real; ++i) {
    Vec acc = Vec::Zero();
    double size = 0, heat = 0, heat_size = 0, mu_max = 0;
    for (Index j = 0; j < t.p.size(); ++j) {
      const Vec r = t.p.x[i] - t.p.x[j];
      const double d = r.norm(), q = d / h;
      if (j == i || q >= 2) continue;
      const Vec g = norm / h * dshape(q) / d * r;
      const Vec v = t.p.v[i] - t.p.v[j];
      const double rho_bar = 0.5 * (t.p.rho[i] + t.p.rho[j]);
      const double mu = std::min(h * v.dot(r) / (d * d + 0.01 * h * h), 0.0);
      const double pi = (-1.0 * 5000.0 * mu + 1.0 * mu * mu) / rho_bar;
      const double fn = std::pow(shape(q) / w_dp, 4);
      const Vec term = t.p.m[j] * ((t.pre.A[i] + t.pre.A[j]).dot(g) + fn * (t.pre.R[i] + t.pre.R[j]).dot(g) - pi * g);
      acc += term;
      size += term.norm();
      const double ht = 0.5 * t.p.m[j] * (pi * v.dot(g) - v.dot(fn * (t.pre.R[i] + t.pre.R[j]).dot(g)));
      heat += ht;
      heat_size += std::abs(ht);
      mu_max = std::max(mu_max, -mu);
    }
    worst = std::max(worst, (a[i] - acc).norm() / size);
    CHECK(std::abs(f.heat[i] - heat) <= 1e-12 * heat_size);
    CHECK(f.mu_max[i] == doctest::Approx(mu_max).epsilon(1e-12));
  }
  CHECK(worst < 1e-12);
}
