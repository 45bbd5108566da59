// particles::RandomField: the imperfection field of density_perturbation, against the statistics
// it is built to have (unit variance, a Gaussian covariance of length L), its periodicity over a
// sector, and its independence of the particles (a function of the position and the seed only).
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include "gransph/particles/random_field.hpp"

using namespace gransph;

TEST_CASE("RandomField: zero mean, unit variance and the covariance exp(-r^2 / 2 L^2) over a large domain") {
  // A domain of 60 L square sampled at L/4: the spatial mean of F(x) F(x + r) over the domain tends
  // to (1/N) sum_n cos(k_n . r), which tends to exp(-r^2 / (2 L^2)) as N grows (k ~ Normal(0, I/L^2)).
  // With N = 2048 modes the mode sum's own sampling error is about 1/sqrt(2N) = 0.016 and the
  // domain's about 1/60 per unit of the covariance; the bounds are 0.06.
  const double L = 1e-4;
  const particles::RandomField F(L, 7, 2048);
  const int n = 240;
  const double h = 0.25 * L;
  for (const double lag : {0.0, 0.5, 1.0, 2.0}) {
    double s = 0, s1 = 0, s2 = 0;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const Vec x(i * h, j * h), y = x + Vec(lag * L, 0.0);
        const double a = F(x);
        s += a * F(y);
        s1 += a;
        s2 += a * a;
      }
    const double N = static_cast<double>(n) * n;
    MESSAGE("lag " << lag << " L: covariance " << s / N << ", mean " << s1 / N);
    CHECK(std::abs(s / N - std::exp(-0.5 * lag * lag)) < 0.06);
    CHECK(std::abs(s1 / N) < 0.06);
    CHECK(std::abs(s2 / N - 1.0) < 0.06);
  }
}

TEST_CASE("RandomField: a seed gives one field, another seed another; polar modes are periodic over the sector") {
  const double L = 2e-4;
  const particles::RandomField a(L, 3, 256), b(L, 3, 256), c(L, 4, 256);
  double diff = 0;
  for (int i = 0; i < 50; ++i) {
    const Vec x(1e-3 * std::cos(i), 1e-3 * std::sin(1.7 * i));
    CHECK(a(x) == b(x));
    diff += std::abs(a(x) - c(x));
  }
  CHECK(diff > 5.0);  // 50 points of two independent unit-variance fields differ by ~1.1 each
  // A 30 deg sector about (1 mm, 0) starting at 10 deg: F at a point and at its image one opening
  // on (across the faces) agree to round-off, at several radii.
  const double opening = std::numbers::pi / 6, start = std::numbers::pi / 18;
  const Vec centre(1e-3, 0.0);
  const particles::RandomField p(L, 5, 256, {centre, start, opening, 9.5e-3});
  for (const double r : {8e-3, 9.5e-3, 11e-3})
    for (const double t : {start + 1e-9, start + 0.2, start + opening - 1e-9}) {
      const Vec x = centre + r * Vec(std::cos(t), std::sin(t));
      const Vec y = centre + r * Vec(std::cos(t + opening), std::sin(t + opening));
      const Vec z = centre + r * Vec(std::cos(t - 5 * opening), std::sin(t - 5 * opening));
      CHECK(std::abs(p(x) - p(y)) < 1e-9);
      CHECK(std::abs(p(x) - p(z)) < 1e-9);
    }
}
