// The internal length's convergence test (cases/internal_length/shear_strip.toml, cases/README.md
// "Internal length"): a softening granular layer sheared across a weak imperfection, to 40 us. With the
// local law the band's width follows the spacing; with R = 200 um and g = 0.1 GPa it does not.
// The band's width is the FWHM of the row-mean gamma1 above its minimum over the sheared section
// (as tools/plot_strip.py measures it, written again here); the load is the mean shear stress of
// the section's particles.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "gransph/io/case_file.hpp"
#include "gransph/solver/simulation.hpp"

using namespace gransph;

namespace {

struct Band {
  double fwhm, peak, shear;  ///< m, 1, Pa
};

Band strip(const std::string& spacing, bool nonlocal) {
  std::vector<std::string> set{"spacing=" + spacing};
  if (nonlocal)
    for (const char* m : {"sic", "sic_weak", "sic_grip"}) {
      set.push_back(std::string("materials.") + m + ".nonlocal_length=200e-6");
      set.push_back(std::string("materials.") + m + ".gradient_modulus=1e8");
    }
  io::Case c = io::read_case(std::string(GRANSPH_SOURCE_DIR) + "/cases/internal_length/shear_strip.toml", set);
  solver::Simulation sim(c);
  while (sim.time() < c.simulation.end_time * (1 - 1e-12)) sim.step();
  const auto& p = sim.particles();
  const double dx = std::stod(spacing), lo = 0.3e-3, hi = 1.7e-3;
  std::map<long, std::pair<double, int>> rows;  // row -> (sum gamma1, count), the section only
  double shear = 0;
  int n = 0;
  for (std::size_t b = 0; b < p.bodies.size(); ++b) {
    const double* g = p.state[b].field("gamma1");
    if (!g) continue;
    for (Index i = p.bodies[b].begin; i < p.bodies[b].end; ++i) {
      const double y = p.x[i][1];
      if (y < lo || y > hi) continue;
      auto& r = rows[static_cast<long>(std::floor(y / dx))];
      r.first += g[i - p.bodies[b].begin];
      ++r.second;
      shear += p.stress[i](0, 1);
      ++n;
    }
  }
  std::vector<double> ys, gs;
  for (const auto& [k, v] : rows) {
    ys.push_back((k + 0.5) * dx);
    gs.push_back(v.first / v.second);
  }
  const double base = *std::min_element(gs.begin(), gs.end());
  const auto k = static_cast<std::size_t>(std::max_element(gs.begin(), gs.end()) - gs.begin());
  const double half = base + 0.5 * (gs[k] - base);
  std::size_t a = k, e = k;
  while (a > 0 && gs[a - 1] >= half) --a;
  while (e + 1 < gs.size() && gs[e + 1] >= half) ++e;
  auto cross = [&](std::size_t below, std::size_t above) {
    return ys[below] + (half - gs[below]) / (gs[above] - gs[below]) * (ys[above] - ys[below]);
  };
  const double left = a > 0 ? cross(a - 1, a) : ys.front(), right = e + 1 < gs.size() ? cross(e + 1, e) : ys.back();
  return {right - left, gs[k], std::abs(shear / n)};
}

}  // namespace

TEST_CASE("internal_length_strip") {
  const Band l50 = strip("50e-6", false), l25 = strip("25e-6", false);
  const Band n50 = strip("50e-6", true), n25 = strip("25e-6", true);
  MESSAGE("local: FWHM ", l50.fwhm * 1e6, " -> ", l25.fwhm * 1e6, " um, peak gamma1 ", l50.peak, " -> ", l25.peak,
          ", shear ", l50.shear / 1e6, " -> ", l25.shear / 1e6, " MPa");
  MESSAGE("R = 200 um: FWHM ", n50.fwhm * 1e6, " -> ", n25.fwhm * 1e6, " um, peak gamma1 ", n50.peak, " -> ", n25.peak,
          ", shear ", n50.shear / 1e6, " -> ", n25.shear / 1e6, " MPa");
  // At 40 us (the case's end). Local: the band narrows with the spacing (measured 178 -> 104 um,
  // as tools/plot_strip.py reads it) and its peak strain grows (2.01 -> 3.28).
  CHECK(l25.fwhm < 0.7 * l50.fwhm);
  CHECK(l25.peak > 1.3 * l50.peak);
  // ... and the load after the peak falls with it (measured 49.8 -> 46.4 MPa, the section's mean).
  CHECK(l25.shear < 0.96 * l50.shear);
  // R = 200 um: the width and the peak move by less than 15% (measured 624 -> 572 um, 0.972 ->
  // 0.983), and the band is several times the local one's at 25 um.
  CHECK(n25.fwhm == doctest::Approx(n50.fwhm).epsilon(0.15));
  CHECK(n25.peak == doctest::Approx(n50.peak).epsilon(0.15));
  CHECK(n25.fwhm > 3 * l25.fwhm);
  // The load after the peak agrees within 2% (measured 58.34 and 58.43 MPa).
  CHECK(n25.shear == doctest::Approx(n50.shear).epsilon(0.02));
}
