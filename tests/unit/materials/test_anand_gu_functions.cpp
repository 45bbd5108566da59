// The Anand-Gu model's pieces against the check values of cases/materials/README.md and closed forms.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <random>
#include <stdexcept>

#include "gransph/materials/anand_gu_functions.hpp"

using namespace gransph::materials::anand_gu;

TEST_CASE("Anand-Gu moduli, fully dense reading (check values of cases/materials/README.md)") {
  const Params p;
  struct Row {
    double eta, E, nu;
  };
  for (const Row r :
       {Row{0.378, 38.3e9, 0.246}, Row{0.84, 208e9, 0.2265}, Row{0.85, 216e9, 0.2261}, Row{1.0, 374e9, 0.22}}) {
    CAPTURE(r.eta);
    const auto m = elastic_moduli(p, r.eta);
    CHECK(m.E == doctest::Approx(r.E).epsilon(0.005));  // the table rounds to 3 figures
    CHECK(m.nu == doctest::Approx(r.nu).epsilon(0.002));
    CHECK(m.K == doctest::Approx(m.E / (3 * (1 - 2 * m.nu))));
  }
}

TEST_CASE("cap pressure eq. 23 (check values of cases/materials/README.md) and the other density functions") {
  const Params p;
  struct Row {
    double eta, pc;
  };
  for (const Row r : {Row{0.378, 0.48e6}, Row{0.5, 6.25e6}, Row{0.7, 112e6}, Row{0.84, 706e6}, Row{0.85, 813e6},
                      Row{0.9, 1771e6}, Row{0.95, 5030e6}}) {
    CAPTURE(r.eta);
    CHECK(cap_pressure(p, r.eta) == doctest::Approx(r.pc).epsilon(0.01));
  }
  CHECK(cap_pressure(p, 0.25) == 0.0);
  for (const double eta : {0.4, 0.6, 0.85, 0.95}) {  // the slope against a central difference
    const double h = 1e-6;
    CHECK(cap_pressure_slope(p, eta) ==
          doctest::Approx((cap_pressure(p, eta + h) - cap_pressure(p, eta - h)) / (2 * h)).epsilon(1e-6));
  }
  CHECK(std::isinf(cap_pressure(p, 1.0)));
  CHECK(cohesion(p, 1.0) == doctest::Approx(10e6));  // c(1) = A = 10 MPa, the text's c (Section 3.1.2)
  CHECK(cohesion(p, 0.3) == 0.0);
  CHECK(saturation_friction(p, 1.0) == doctest::Approx(0.05 + 0.071 * 0.7));
  CHECK(friction_hardening(p, saturation_friction(p, 0.8), 0.8) == doctest::Approx(0.0));
  CHECK(friction_hardening(p, 0.01, 0.8) > 0.0);  // mu below saturation grows
  CHECK(friction_hardening(p, 0.5, 0.8) < 0.0);   // above, it softens back
  CHECK(dilatancy(p, 0.05) == 0.0);
  // Tension limit: s(p0) = 0 (eq. 26 in its atanh reading).
  const double c = cohesion(p, 0.9), mu = 0.3;
  CHECK(shear_strength(p, tension_limit(p, mu, c), mu, c) == doctest::Approx(0.0).scale(1e6));
  CHECK(tension_limit(p, mu, c) < 0.0);
}

TEST_CASE("distortion yield: the critical plane maximises tau - s(sigma) over the plane angle") {
  const Params p;
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-3e9, 5e8);
  for (int k = 0; k < 200; ++k) {
    std::array<double, 3> s{u(rng), u(rng), u(rng)};
    std::sort(s.begin(), s.end(), std::greater<>());
    const double mu = 0.05 + 0.6 * (k % 7) / 6.0, c = 5e6;
    const auto d = distortion(p, s, mu, c, Corner::none);
    // Brute force over the angle: tau(xi) - s(sigma(xi)), eqs. 5-6.
    double best = -1e300;
    for (int j = 0; j <= 20000; ++j) {
      const double xi = 0.5 * std::numbers::pi * j / 20000;
      const double tau = 0.5 * std::sin(2 * xi) * (s[0] - s[2]);
      const double sg = -0.5 * (s[0] + s[2]) + 0.5 * std::cos(2 * xi) * (s[0] - s[2]);
      best = std::max(best, tau - shear_strength(p, sg, mu, c));
    }
    CHECK(d.phi1 == doctest::Approx(best).scale(std::abs(s[0] - s[2]) + 1e6).epsilon(1e-7));
    // P:T = tau and -N:T = sigma on the critical plane (eqs. 15-17).
    CHECK(d.P[0] * s[0] + d.P[2] * s[2] == doctest::Approx(d.tau).scale(1e6));
    CHECK(-(d.N[0] * s[0] + d.N[2] * s[2]) == doctest::Approx(d.sigma).scale(1e6));
  }
}

TEST_CASE("critical plane: sigma solves its equation to 1e-14 of |sigma| + s*, for mu up to 1 and GPa stresses") {
  // g(sigma) = sigma + (s1 + s3)/2 + ((s1 - s3)/2) sin(atan(mu~(sigma))) = 0 (eqs. 6-7), evaluated
  // with std::tanh (not the solver's one-exp form) in long double.
  const Params p;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-3e9, 5e8);
  auto g = [&](const std::array<double, 3>& s, double mu, long double sg) {
    const long double t = std::tanh(static_cast<long double>(mu) * sg / p.s_star), mt = mu * (1 - t * t);
    return sg + 0.5L * (s[0] + s[2]) + 0.5L * (s[0] - s[2]) * mt / std::sqrt(1 + mt * mt);
  };
  for (int k = 0; k < 2000; ++k) {
    std::array<double, 3> s{u(rng), u(rng), u(rng)};
    std::sort(s.begin(), s.end(), std::greater<>());
    const double mu = 0.02 + 0.98 * (k % 11) / 10.0;
    const auto d = distortion(p, s, mu, 5e6, Corner::none);
    const double tol = 1e-14 * (std::abs(d.sigma) + p.s_star);
    CHECK(std::abs(static_cast<double>(g(s, mu, d.sigma))) <= tol);
    CHECK(std::abs(d.tanh_x - std::tanh(mu * d.sigma / p.s_star)) <= 4e-16);
  }
  for (const double x : {-20.0, -1.0, -1e-3, -1e-9, 0.0, 1e-12, 1e-5, 0.3, 2.0, 40.0}) {
    const auto th = tanh_sech2(x);
    CHECK(std::abs(th.t - std::tanh(x)) <= 4e-16);
    CHECK(std::abs(th.sech2 - 1.0 / (std::cosh(x) * std::cosh(x))) <= 4e-16);
  }
}

TEST_CASE("distortion bound: never below phi1; tight (1e-3 of the radius) where tanh is nearly linear") {
  const Params p;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-3e9, 0.0);
  int applied = 0;
  for (int k = 0; k < 5000; ++k) {
    std::array<double, 3> s{u(rng), u(rng), u(rng)};
    std::sort(s.begin(), s.end(), std::greater<>());
    const double mu = 0.02 + 0.98 * (k % 11) / 10.0, c = 1e6 * (k % 5);
    const double phi1 = distortion(p, s, mu, c, Corner::none).phi1, b = distortion_bound(p, s, mu, c);
    CHECK(b >= phi1 - 1e-9 * (std::abs(s[2]) + p.s_star));
    applied += std::isfinite(b);
  }
  CHECK(applied == 5000);
  // Small stresses (mu sigma / s* <= 0.02): the chord is within a part in 1e3 of s(sigma).
  const std::array<double, 3> s{-2e6, -5e6, -1e7};
  const double R = 0.5 * (s[0] - s[2]);
  CHECK(distortion_bound(p, s, 0.5, 1e6) ==
        doctest::Approx(distortion(p, s, 0.5, 1e6, Corner::none).phi1).scale(R).epsilon(1e-3));
  CHECK(std::isinf(distortion_bound(p, {1e6, -1e6, -2e7}, 0.5, 1e6)));  // a tensile principal stress
}

TEST_CASE("distortion gradient is P + mu~ N (envelope theorem), against finite differences") {
  const Params p;
  const std::array<double, 3> s{-2e8, -6e8, -1.5e9};
  const double mu = 0.4, c = 8e6;
  const auto d = distortion(p, s, mu, c, Corner::none);
  for (int i = 0; i < 3; ++i) {
    auto sp = s, sm = s;
    sp[static_cast<std::size_t>(i)] += 1e3;
    sm[static_cast<std::size_t>(i)] -= 1e3;
    const double fd = (distortion(p, sp, mu, c, Corner::none).phi1 - distortion(p, sm, mu, c, Corner::none).phi1) / 2e3;
    CHECK(fd == doctest::Approx(d.P[static_cast<std::size_t>(i)] + d.mu_tilde * d.N[static_cast<std::size_t>(i)])
                    .epsilon(1e-6)
                    .scale(1e-3));
  }
}

TEST_CASE("the main plane (1,3) bounds the others: phi1 on (1,2) and (2,3) never exceeds it (Mohr circles nest)") {
  // The circles of (s1, s2) and (s2, s3) lie inside that of (s1, s3), and s(sigma) rises with
  // sigma, so max(tau - s) over the big circle bounds the small ones: admissibility needs only (1,3).
  const Params p;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-3e9, 5e8);
  for (int k = 0; k < 500; ++k) {
    std::array<double, 3> s{u(rng), u(rng), u(rng)};
    std::sort(s.begin(), s.end(), std::greater<>());
    const double mu = 0.05 + 0.6 * (k % 7) / 6.0, c = 5e6;
    const double f13 = distortion(p, s, mu, c, Corner::none).phi1;
    const double f12 = distortion(p, {s[0], 0.5 * (s[0] + s[1]), s[1]}, mu, c, Corner::none).phi1;
    const double f23 = distortion(p, {s[1], 0.5 * (s[1] + s[2]), s[2]}, mu, c, Corner::none).phi1;
    CHECK(f12 <= f13 + 1e-6);
    CHECK(f23 <= f13 + 1e-6);
  }
}

TEST_CASE("flow tensors: P traceless, N of trace 1 in all three cases (eqs. 19 and 21 without their leading 1/2)") {
  const Params p;
  for (const auto corner : {Corner::none, Corner::lower_edge, Corner::upper_edge}) {
    const auto d = distortion(p, {-1e8, -5e8, -5e8}, 0.3, 1e6, corner);
    CHECK(d.P[0] + d.P[1] + d.P[2] == doctest::Approx(0.0));
    CHECK(d.N[0] + d.N[1] + d.N[2] == doctest::Approx(1.0));
  }
}

TEST_CASE("cap: phi2 = 0 on the surface, gradient against finite differences, inactive below p_c/2") {
  const Params p;
  const double eta = 0.7, pc = cap_pressure(p, eta);
  // A hydrostatic state at p_bar = p_c is on the cap's apex: phi2 = 0.
  CHECK(cap(p, {-pc, -pc, -pc}, eta).phi2 == doctest::Approx(0.0).scale(pc));
  const std::array<double, 3> s{-0.6 * pc, -0.8 * pc, -1.1 * pc};
  const auto c0 = cap(p, s, eta);
  for (int i = 0; i < 3; ++i) {
    auto sp = s, sm = s;
    sp[static_cast<std::size_t>(i)] += 1e2;
    sm[static_cast<std::size_t>(i)] -= 1e2;
    const double fd = (cap(p, sp, eta).phi2 - cap(p, sm, eta).phi2) / 2e2;
    CHECK(fd == doctest::Approx(c0.M2[static_cast<std::size_t>(i)]).epsilon(1e-6));
  }
  CHECK(std::isinf(cap(p, {-0.1 * pc, -0.2 * pc, -0.3 * pc}, eta).phi2));
}

TEST_CASE("Anand-Gu parameter validation names the parameter") {
  Params p;
  p.cohesion_a = 600e6;
  CHECK_THROWS_WITH_AS(validate(p), doctest::Contains("cohesion_a"), std::invalid_argument);
  p = {};
  p.eta_m = 1.0;
  CHECK_THROWS_WITH_AS(validate(p), doctest::Contains("eta_m"), std::invalid_argument);
  CHECK_NOTHROW(validate(Params{}));
}

TEST_CASE("plane flow derivatives (the return map's analytic Jacobian) against central differences") {
  // Random planes over compression and tension, mu on both sides of mu_cv (beta of both signs):
  // every derivative of phi1 and of the flow M = (P + beta N)/|P + beta N| within 1e-6 of its
  // difference quotient (relative to the quantity's scale).
  Params p;
  p.mu_cv = 0.5;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double c = 8e6;
  for (int trial = 0; trial < 300; ++trial) {
    const double sb = -3e9 * (0.5 + 0.5 * u(rng)), sa = sb + 1.5e9 * (0.5 + 0.5 * u(rng)) + 1e6;
    const double mu = 0.5 + 0.3 * u(rng);
    CAPTURE(sa);
    CAPTURE(sb);
    CAPTURE(mu);
    const auto f = plane_flow(p, sa, sb, mu, c);
    auto diff = [&](auto&& get, int which) {
      const double h = which == 2 ? 1e-6 : 1e-6 * std::max(std::abs(sa), std::abs(sb));
      auto at = [&](double d) {
        return get(plane_flow(p, sa + (which == 0 ? d : 0), sb + (which == 1 ? d : 0), mu + (which == 2 ? d : 0), c));
      };
      return (at(h) - at(-h)) / (2 * h);
    };
    auto phi = [](const PlaneFlow& g) { return g.phi1; };
    auto Ma = [](const PlaneFlow& g) { return g.M_a; };
    auto Mb = [](const PlaneFlow& g) { return g.M_b; };
    const double S = std::max(std::abs(sa), std::abs(sb));
    CHECK(f.dphi_da == doctest::Approx(diff(phi, 0)).epsilon(1e-6));
    CHECK(f.dphi_db == doctest::Approx(diff(phi, 1)).epsilon(1e-6));
    CHECK(std::abs(f.dphi_dmu - diff(phi, 2)) < 1e-6 * S);
    CHECK(std::abs(f.dMa_da - diff(Ma, 0)) * S < 1e-6);
    CHECK(std::abs(f.dMa_db - diff(Ma, 1)) * S < 1e-6);
    CHECK(std::abs(f.dMb_da - diff(Mb, 0)) * S < 1e-6);
    CHECK(std::abs(f.dMb_db - diff(Mb, 1)) * S < 1e-6);
    CHECK(std::abs(f.dMa_dmu - diff(Ma, 2)) < 1e-6);
    CHECK(std::abs(f.dMb_dmu - diff(Mb, 2)) < 1e-6);
  }
  // The hardening and cohesion slopes.
  for (const double eta : {0.5, 0.85, 0.97})
    for (const double mu : {0.3, 0.52, 0.6}) {
      const double h = 1e-7;
      const auto sl = friction_hardening_slopes(p, mu, eta);
      CHECK(sl[0] ==
            doctest::Approx((friction_hardening(p, mu + h, eta) - friction_hardening(p, mu - h, eta)) / (2 * h))
                .epsilon(1e-5));
      CHECK(sl[1] ==
            doctest::Approx((friction_hardening(p, mu, eta + h) - friction_hardening(p, mu, eta - h)) / (2 * h))
                .epsilon(1e-5));
      CHECK(cohesion_slope(p, eta) ==
            doctest::Approx((cohesion(p, eta + h) - cohesion(p, eta - h)) / (2 * h)).epsilon(1e-6));
    }
}

TEST_CASE("cap flow derivatives (the mixed sets' analytic Jacobian) against central differences") {
  // Random principal stresses on both sides of p-bar = p_c/2 (the extended branch clips the
  // pressure term there) and densities over the cap's range: d phi2/d s = M2 (eq. 24, associated),
  // d M2/d s, d M2/d eta and d phi2/d eta within 1e-6 of their difference quotients.
  Params p;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 300; ++trial) {
    const double eta = 0.4 + 0.55 * u(rng);
    const double pc = cap_pressure(p, eta);
    const double pbar = pc * (0.2 + 1.0 * u(rng)), tau = pc * (0.05 + 0.5 * u(rng));
    const std::array<double, 3> s{-pbar + tau * (0.2 + u(rng)), -pbar - tau * 0.3 * u(rng),
                                  -pbar - tau * (0.5 + u(rng))};
    CAPTURE(eta);
    CAPTURE(pbar / pc);
    CAPTURE(tau / pc);
    if (std::abs(pbar - 0.5 * pc) < 1e-3 * pc) continue;  // the kink of the extension
    const auto c = cap(p, s, eta, true, true);
    const double hs = 1e-6 * pc, he = 1e-7;
    for (int j = 0; j < 3; ++j) {
      auto at = [&](double d) {
        auto t = s;
        t[static_cast<std::size_t>(j)] += d;
        return cap(p, t, eta, true);
      };
      const auto up = at(hs), dn = at(-hs);
      CHECK(std::abs(c.M2[static_cast<std::size_t>(j)] - (up.phi2 - dn.phi2) / (2 * hs)) < 1e-6);
      for (int i = 0; i < 3; ++i)
        CHECK(std::abs(c.dM2_ds[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] -
                       (up.M2[static_cast<std::size_t>(i)] - dn.M2[static_cast<std::size_t>(i)]) / (2 * hs)) *
                  pc <
              1e-5);
    }
    const auto up = cap(p, s, eta + he, true, true), dn = cap(p, s, eta - he, true, true);
    CHECK(c.dphi2_deta == doctest::Approx((up.phi2 - dn.phi2) / (2 * he)).epsilon(1e-5));
    for (std::size_t i = 0; i < 3; ++i)
      CHECK(std::abs(c.dM2_deta[i] - (up.M2[i] - dn.M2[i]) / (2 * he)) < 1e-5 * (1 + std::abs(c.dM2_deta[i])));
  }
}
