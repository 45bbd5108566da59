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

enum class Form { local, integral, gradient };

Band strip(const std::string& spacing, Form form) {
  std::vector<std::string> set{"spacing=" + spacing};
  // The integral form at R = 200 um and the gradient form at l = R/4 = 50 um: the same
  // long-wave coefficient g R^2/16 = g l^2 (cases/materials/README.md).
  if (form != Form::local)
    for (const char* m : {"sic", "sic_weak", "sic_grip"}) {
      set.push_back(std::string("materials.") + m +
                    (form == Form::integral ? ".nonlocal_length=200e-6" : ".gradient_length=50e-6"));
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
  const Band l50 = strip("50e-6", Form::local), l25 = strip("25e-6", Form::local);
  const Band n50 = strip("50e-6", Form::integral), n25 = strip("25e-6", Form::integral);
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

TEST_CASE("internal_length_strip_gradient") {
  // The gradient form at l = 50 um, g = 0.1 GPa (the integral form's long-wave coefficient), to
  // 40 us: width and peak within 15% from 50 to 25 um (measured 628 -> 566 um, 0.969 -> 1.003;
  // tools/strip_study with L=5e-5), the band several times the local one's at 25 um (104 um), and
  // the load after the peak within 2% (measured 60.7 and 60.3 MPa, tools/plot_strip.py's end value;
  // here the section's mean).
  const Band l25 = strip("25e-6", Form::local);
  const Band g50 = strip("50e-6", Form::gradient), g25 = strip("25e-6", Form::gradient);
  MESSAGE("l = 50 um: FWHM ", g50.fwhm * 1e6, " -> ", g25.fwhm * 1e6, " um, peak gamma1 ", g50.peak, " -> ", g25.peak,
          ", shear ", g50.shear / 1e6, " -> ", g25.shear / 1e6, " MPa");
  CHECK(g25.fwhm == doctest::Approx(g50.fwhm).epsilon(0.15));
  CHECK(g25.peak == doctest::Approx(g50.peak).epsilon(0.15));
  CHECK(g25.fwhm > 3 * l25.fwhm);
  CHECK(g25.shear == doctest::Approx(g50.shear).epsilon(0.02));
}

TEST_CASE(
    "density_perturbation: each ceramic particle starts at eta0 (1 + a F(x)) with rho = rho_s eta, its volume "
    "unchanged") {
  // The cylinder's 15 deg sector at 100 um, with and without a perturbation of 2% and L = 100 um.
  const std::string path = std::string(GRANSPH_SOURCE_DIR) + "/cases/cylinder_collapse/sic.toml";
  const std::vector<std::string> base{"spacing=100e-6"};
  auto with = base;
  with.push_back(
      "bodies.ceramic.density_perturbation={amplitude = 0.02, correlation_length = 1e-4, radius = 9.5e-3, seed = 3}");
  const io::Case c0 = io::read_case(path, base), c1 = io::read_case(path, with);
  const solver::Simulation s0(c0), s1(c1);
  const auto &p0 = s0.particles(), &p1 = s1.particles();
  REQUIRE(p0.n_real == p1.n_real);
  const auto& law = std::get<materials::AnandGu>(c1.materials[static_cast<std::size_t>(p1.bodies[1].material)].law);
  const double eta0 = law.params().initial_relative_density, rho_s = law.params().solid_density;
  const auto& b = p1.bodies[1];
  const double* eta = p1.state[1].field("eta");
  double sum = 0, sum2 = 0, worst = 0;
  for (Index i = b.begin; i < b.end; ++i) {
    const double f = eta[i - b.begin] / eta0 - 1;
    sum += f;
    sum2 += f * f;
    worst = std::max({worst, std::abs(p1.rho[i] / (rho_s * eta[i - b.begin]) - 1),
                      std::abs((p1.m[i] / p1.rho[i]) / (p0.m[i] / p0.rho[i]) - 1)});
  }
  const double n = static_cast<double>(b.end - b.begin);
  const double sd = std::sqrt(sum2 / n - (sum / n) * (sum / n));
  MESSAGE("eta / eta0 - 1 over " << n << " particles: mean " << sum / n << ", standard deviation " << sd);
  CHECK(worst < 1e-14);
  // About 30 x 25 correlation lengths in the layer: the sample's deviation within 25% of the
  // amplitude, its mean within 0.2 amplitudes of 0.
  CHECK(sd == doctest::Approx(0.02).epsilon(0.25));
  CHECK(std::abs(sum / n) < 0.2 * 0.02);
  // The copper bodies are untouched.
  for (Index i = 0; i < p1.bodies[0].end; ++i) CHECK(p1.m[i] == p0.m[i]);
}
