// The band detector on synthetic gamma1 profiles with known bands.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "gransph/analysis/bands.hpp"

using namespace gransph;

TEST_CASE("find_bands: Gaussian bands on a background, widths and integrals against closed forms") {
  // Arc of 2 mm (periodic) on a circle of radius 8 mm, sampled every 2 um; three Gaussian bands
  // of amplitude A and standard deviation w on a background 0.1 (one across the periodic seam).
  const double r = 8e-3, arc = 2e-3, ds = 2e-6, w = 20e-6, A = 0.3, bg = 0.1;
  const int n = static_cast<int>(arc / ds);
  const double centres[3] = {0.3e-3, 1.1e-3, 1.98e-3};
  std::vector<double> g(static_cast<std::size_t>(n));
  for (int m = 0; m < n; ++m) {
    const double s = (m + 0.5) * ds;
    double v = bg;
    for (const double c : centres)
      for (const double shift : {-arc, 0.0, arc}) v += A * std::exp(-std::pow(s - c - shift, 2) / (2 * w * w));
    g[static_cast<std::size_t>(m)] = v;
  }
  const auto bands = analysis::find_bands(g, ds, 0.0, r, 0.02);
  REQUIRE(bands.size() == 3);
  for (std::size_t k = 0; k < 3; ++k) {
    CAPTURE(k);
    const auto& b = bands[k];
    const double c = std::fmod(b.theta * r, arc);
    CHECK(std::abs(c - centres[k]) < 0.1 * ds);
    CHECK(b.peak == doctest::Approx(A + bg).epsilon(1e-3));
    CHECK(b.background == doctest::Approx(bg).epsilon(1e-3));
    CHECK(b.fwhm == doctest::Approx(2 * std::sqrt(2 * std::log(2.0)) * w).epsilon(0.01));
    // The paper's 95% width: where A exp(-x^2/2w^2) + bg = 0.95 (A + bg).
    const double x95 = w * std::sqrt(2 * std::log(A / (0.95 * (A + bg) - bg)));
    CHECK(b.width95 == doctest::Approx(2 * x95).epsilon(0.03));
    CHECK(b.integral == doctest::Approx(A * w * std::sqrt(2 * std::numbers::pi)).epsilon(0.01));
  }
  // A flat profile with noise below the prominence floor: no band.
  std::vector<double> flat(200, 0.2);
  for (std::size_t m = 0; m < flat.size(); ++m) flat[m] += 0.005 * std::sin(0.37 * static_cast<double>(m));
  CHECK(analysis::find_bands(flat, ds, 0.0, r, 0.02).empty());
}

TEST_CASE("band orientation: a straight band at psi to the radial direction reads psi") {
  // A lattice patch at 10 mm from the axis (the radial direction is nearly +x across it) with
  // a Gaussian band through it running at +-35 deg to the radial direction.
  const double l = 20e-6, w = 40e-6;
  for (const double psi_deg : {35.0, -35.0}) {
    const double psi = psi_deg * std::numbers::pi / 180.0;
    const Vec t(std::cos(psi), std::sin(psi)), nrm(-t[1], t[0]), c(10e-3, 0.0);
    std::vector<Vec> x;
    std::vector<double> g;
    for (int i = -25; i <= 25; ++i)
      for (int j = -25; j <= 25; ++j) {
        const Vec p = c + Vec(i * l, j * l);
        x.push_back(p);
        g.push_back(0.1 + 0.3 * std::exp(-std::pow((p - c).dot(nrm), 2) / (2 * w * w)));
      }
    const auto o = analysis::band_orientation(x, g, Vec::Zero(), l);
    double sa = 0, sw = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      if ((x[i] - c).norm() > 0.3e-3) continue;  // away from the patch's edges
      sa += o[i].second * o[i].first;
      sw += o[i].second;
    }
    CAPTURE(psi_deg);
    CHECK(sa / sw * 180.0 / std::numbers::pi == doctest::Approx(psi_deg).epsilon(0.02));
  }
}

TEST_CASE("frames_until: the series up to the frame nearest the time") {
  // Frames are written at the first step past each interval, so their times sit just above it.
  const std::vector<std::pair<double, std::string>> series = {
      {0.0, "f0"}, {1.0003e-6, "f1"}, {2.0004e-6, "f2"}, {3.0001e-6, "f3"}};
  CHECK(analysis::frames_until(series, std::numeric_limits<double>::infinity()) == series);
  CHECK(analysis::frames_until(series, 2e-6).back().second == "f2");
  CHECK(analysis::frames_until(series, 2e-6).size() == 3);
  CHECK(analysis::frames_until(series, 2.4e-6).back().second == "f2");
  CHECK(analysis::frames_until(series, 2.6e-6).back().second == "f3");
  CHECK(analysis::frames_until(series, 1e-3) == series);
  CHECK(analysis::frames_until(series, 0.0).size() == 1);
  CHECK(analysis::frames_until({}, 1e-6).empty());
}

TEST_CASE("circle statistics: the mean and the pooled spacing against their closed forms") {
  // Two circles of a 30 deg sector (12 copies): r = 10 mm with 5 bands (60 on the full circle)
  // and r = 20 mm with 1 band (12), and a third circle without bands, which neither counts.
  constexpr double pi = std::numbers::pi;
  auto circle = [](double r, int n) {
    analysis::Circle c{};
    c.radius = r;
    for (int k = 0; k < n; ++k)
      c.bands.push_back(analysis::BandCrossing{(k + 0.5) * (pi / 6) / n, 0.3 + 0.01 * k, 0.1, 50e-6, 20e-6, 1e-6});
    return c;
  };
  const std::vector<analysis::Circle> circles = {circle(10e-3, 5), circle(20e-3, 1), circle(30e-3, 0)};
  const auto st = analysis::circle_statistics(circles, 12);
  CHECK(st.count_full_circle == doctest::Approx((60.0 + 12.0) / 2));
  // Mean of 2 pi r / N: (2 pi 10 mm / 60 + 2 pi 20 mm / 12) / 2 = 6.109 mm, dominated by the
  // one-band circle; pooled: 2 pi (10 + 20) mm / 72 = 2.618 mm.
  CHECK(st.spacing_m == doctest::Approx((2 * pi * 10e-3 / 60 + 2 * pi * 20e-3 / 12) / 2).epsilon(1e-12));
  CHECK(st.spacing_pooled_m == doctest::Approx(2 * pi * 30e-3 / 72).epsilon(1e-12));
  // Evenly spaced bands: every gap on the inner circle is its arc per band, and the single band
  // of the outer circle has the sector's arc as its gap.
  const double g1 = 10e-3 * (pi / 6) / 5, g2 = 20e-3 * pi / 6;
  const double mg = (5 * g1 + g2) / 6;
  CHECK(st.spacing_std_m == doctest::Approx(std::sqrt((5 * (g1 - mg) * (g1 - mg) + (g2 - mg) * (g2 - mg)) / 5)));
  CHECK(st.peak_gamma1 == doctest::Approx(0.34));
  CHECK(st.fwhm_m == doctest::Approx(50e-6));
  // No circle with a band: zeros, not NaN.
  const auto none = analysis::circle_statistics({circle(10e-3, 0)}, 12);
  CHECK(none.spacing_pooled_m == 0.0);
  CHECK(none.count_full_circle == 0.0);
}
