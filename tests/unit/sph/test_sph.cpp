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
  MatD L;
  L << -300.0, 40.0, 10.0, 200.0;
  Patch t = make_patch(L, Vec(1.0, 2.0));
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
