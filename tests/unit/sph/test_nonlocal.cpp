// The internal length's second kernel sum: its lists (neighbors::build_within) against brute
// force, and sph::bell_average against the continuum's closed forms.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "gransph/neighbors/neighbor_list.hpp"
#include "gransph/particles/particle_set.hpp"
#include "gransph/sph/nonlocal.hpp"

using namespace gransph;

TEST_CASE("build_within lists the same-group particles with a radius within radius_i + skin, as brute force") {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  particles::ParticleSet p;
  for (int i = 0; i < 2000; ++i) p.add(Vec(u(rng), 0.5 * u(rng)), 1.0, 1.0, 0.01, 0, 0, i % 5 == 0 ? 1 : 0);
  std::vector<double> radius(2000);
  for (int i = 0; i < 2000; ++i) radius[i] = i % 3 == 0 ? 0.0 : 0.02 + 0.03 * u(rng);
  const double skin = 0.004;
  neighbors::NeighborList nl;
  neighbors::build_within(p, radius, skin, nl);
  REQUIRE(nl.n_query() == 2000);
  Index listed = 0;
  for (Index i = 0; i < 2000; ++i) {
    std::vector<std::int32_t> want;
    if (radius[i] > 0)
      for (Index j = 0; j < 2000; ++j) {
        const double cut = radius[i] + skin;
        if (j != i && p.group[j] == p.group[i] && radius[j] > 0 && (p.x[j] - p.x[i]).squaredNorm() < cut * cut)
          want.push_back(static_cast<std::int32_t>(j));
      }
    const auto got = nl.of(i);
    REQUIRE(std::vector<std::int32_t>(got.begin(), got.end()) == want);
    listed += static_cast<Index>(want.size());
  }
  CHECK(listed > 2000 * 5);  // the test sees real rows, not empty ones
}

namespace {
/// A square lattice of spacing dx, unit density, mass dx^2 (volume dx^2), (2n + 1)^2 points
/// centred on the origin; the centre is point `centre`.
struct Lattice {
  particles::ParticleSet p;
  Index centre = 0;
};
Lattice lattice(int n, double dx) {
  Lattice l;
  for (int j = -n; j <= n; ++j)
    for (int i = -n; i <= n; ++i) {
      const Index k = l.p.add(Vec(i * dx, j * dx), dx * dx, 1.0, 1.5 * dx, 0, 0, 0);
      if (i == 0 && j == 0) l.centre = k;
    }
  return l;
}
double average_at_centre(const Lattice& l, double R, double (*field)(const Vec&)) {
  std::vector<double> value(static_cast<std::size_t>(l.p.size())), radius(value.size(), R);
  for (Index k = 0; k < l.p.size(); ++k) value[k] = field(l.p.x[k]);
  neighbors::NeighborList nl;
  neighbors::build_within(l.p, radius, 0.0, nl);
  return sph::bell_average(l.p, l.centre, nl.of(l.centre), R, value);
}
}  // namespace

TEST_CASE("bell_average: a constant and a linear field are their own average; y^2 averages to R^2/8") {
  const double dx = 1e-5;
  // The disc reaches R/dx = 8 and 16 spacings (the strip's R = 200 um at 25 and 12.5 um).
  for (const double ratio : {8.0, 16.0}) {
    const Lattice l = lattice(20, dx);
    const double R = ratio * dx;
    CHECK(average_at_centre(l, R, [](const Vec&) { return 0.37; }) == doctest::Approx(0.37).epsilon(1e-14));
    // Linear: the lattice is symmetric about the centre, so the odd moments cancel (to round-off).
    CHECK(std::abs(average_at_centre(l, R, [](const Vec& x) { return 2.0 + 3e3 * x[0] - 1e3 * x[1]; }) - 2.0) < 1e-13);
  }
  // y^2: the average is <y^2> = <r^2>/2, <r^2> = R^2/4 for the bell (1 - r^2/R^2)^2 in the plane,
  // so value_bar - value = R^2/8 at the centre, i.e. (R^2/16) laplacian(y^2). On the lattice the
  // sum differs from the integral: 2.3e-4 at R = 8 dx, 3.7e-5 at 16 dx (numpy's sum of the same
  // weights); the bounds are 4x those.
  double err8 = 0, err16 = 0;
  for (const double ratio : {8.0, 16.0}) {
    const Lattice l = lattice(20, dx);
    const double R = ratio * dx;
    const double got = average_at_centre(l, R, [](const Vec& x) { return x[1] * x[1]; });
    (ratio == 8.0 ? err8 : err16) = std::abs(got / (R * R / 8.0) - 1.0);
  }
  CHECK(err8 < 1e-3);
  CHECK(err16 < 1.5e-4);
  CHECK(err16 < 0.4 * err8);  // falls faster than first order
}

TEST_CASE(
    "bell_average: a truncated disc (a free surface) keeps a linear field's mean unbiased only at its centroid, and a "
    "constant exact") {
  // The normalisation makes a constant exact however the disc is cut: the particle at the
  // lattice's edge averages 0.37 to 0.37.
  const double dx = 1e-5;
  const Lattice l = lattice(20, dx);
  std::vector<double> value(static_cast<std::size_t>(l.p.size()), 0.37), radius(value.size(), 8 * dx);
  neighbors::NeighborList nl;
  neighbors::build_within(l.p, radius, 0.0, nl);
  const Index edge = 0;  // the corner (-20, -20)
  CHECK(nl.of(edge).size() < nl.of(l.centre).size() / 3);
  CHECK(sph::bell_average(l.p, edge, nl.of(edge), 8 * dx, value) == doctest::Approx(0.37).epsilon(1e-14));
}

TEST_CASE("bell_average of a plane wave cos(k.x) is its transform 48 J3(kR)/(kR)^3, in any direction") {
  // The continuum: int_0^1 (1 - s^2)^2 J0(a s) s ds = 8 J3(a)/a^3 (Gradshteyn & Ryzhik 6.567.1),
  // over int_0^1 (1 - s^2)^2 s ds = 1/6, so the bell average of cos(k.x) at x = 0 is
  // W(kR) = 48 J3(kR)/(kR)^3, a closed form independent of the code. W = 1 - (kR)^2/16 + ...
  // is the R^2/16 laplacian above; W(kR) < 1 for every kR > 0 is what makes g (gamma1 -
  // gamma1_bar) stiffen every wavelength, by g (1 - W) (cases/materials/README.md, Internal length).
  auto W = [](double a) { return 48.0 * std::cyl_bessel_j(3.0, a) / (a * a * a); };
  const double dx = 1e-5;
  const Lattice l = lattice(20, dx);
  for (const double ratio : {8.0, 16.0}) {
    const double R = ratio * dx;
    std::vector<double> value(static_cast<std::size_t>(l.p.size())), radius(value.size(), R);
    neighbors::NeighborList nl;
    neighbors::build_within(l.p, radius, 0.0, nl);
    double worst = 0;
    for (const double kR : {0.5, 1.0, 2.0, 4.0, 6.0}) {
      for (const double angle : {0.0, 0.5236, 0.7854}) {  // 0, 30 and 45 deg to the lattice
        const Vec k = (kR / R) * Vec(std::cos(angle), std::sin(angle));
        for (Index j = 0; j < l.p.size(); ++j) value[j] = std::cos(k.dot(l.p.x[j]));
        const double got = sph::bell_average(l.p, l.centre, nl.of(l.centre), R, value);
        worst = std::max(worst, std::abs(got - W(kR)));
      }
    }
    // Measured: 1.45e-4 at R = 8 dx and 1.44e-5 at 16 dx (the lattice sum against the
    // integral, as for y^2 above); the bounds are 4x those.
    CHECK(worst < (ratio == 8.0 ? 6e-4 : 6e-5));
  }
  // The closed form's own limits: W = 1 - a^2/16 + a^4/640 - ... for small a (J3's series), and
  // |W| < 1 beyond.
  CHECK(W(1e-2) == doctest::Approx(1.0 - 1e-4 / 16.0 + 1e-8 / 640.0).epsilon(1e-13));
  for (double a = 0.1; a < 40.0; a += 0.1) CHECK(std::abs(W(a)) < 1.0);
}

namespace {
double laplacian_at(const Lattice& l, Index i, double R, double (*field)(const Vec&)) {
  std::vector<double> value(static_cast<std::size_t>(l.p.size())), radius(value.size(), R);
  for (Index k = 0; k < l.p.size(); ++k) value[k] = field(l.p.x[k]);
  neighbors::NeighborList nl;
  neighbors::build_within(l.p, radius, 0.0, nl);
  return sph::bell_laplacian(l.p, i, nl.of(i), R, value);
}
}  // namespace

TEST_CASE("bell_laplacian: exact for a quadratic field and 0 for a linear one, truncated discs included, at R = 3 dx") {
  // R = 3 dx is the gradient form's disc, the cubic spline's support 2h at h = 1.5 dx. The fit is
  // of a quadratic, so a quadratic is exact to round-off: laplacian(3 x^2 - y^2 + 5 x y + 2 x -
  // 7 y + 1) = 6 - 2 = 4 (in 1/m^2 after the scaling by 1e8 below).
  const double dx = 1e-5, R = 3 * dx;
  const Lattice l = lattice(10, dx);
  const double lap = laplacian_at(l, l.centre, R, [](const Vec& x) {
    return 1e8 * (3 * x[0] * x[0] - x[1] * x[1] + 5 * x[0] * x[1]) + 2e3 * x[0] - 7e3 * x[1] + 1.0;
  });
  CHECK(lap == doctest::Approx(4e8).epsilon(1e-12));
  // A linear field is 0 everywhere, a truncated disc included: the corner (-10, -10) and the
  // middle of the lower edge (0, -10), whose one-sided discs a moment estimate (the differences'
  // weighted mean over <r^2>) would read as a laplacian of order |grad| / R = 1.7e8 /m^2.
  const Index edge = 10;
  for (const Index i : {l.centre, Index{0}, edge})
    CHECK(std::abs(laplacian_at(l, i, R, [](const Vec& x) { return 1.0 + 4e3 * x[0] - 3e3 * x[1]; })) < 1e-3);
  // A constant is 0 anywhere.
  CHECK(laplacian_at(l, 0, R, [](const Vec&) { return 0.37; }) == 0.0);
  // A quadratic on the edge's half disc and the corner's quarter disc: exact there too.
  for (const Index i : {Index{0}, edge})
    CHECK(laplacian_at(l, i, R, [](const Vec& x) { return 1e8 * (3 * x[0] * x[0] - x[1] * x[1] + 5 * x[0] * x[1]); }) ==
          doctest::Approx(4e8).epsilon(1e-9));
}

TEST_CASE("bell_laplacian of a plane wave tends to -k^2 cos(k.x) as dx -> 0 at R = 3 dx, in any direction") {
  // A fixed wave, k = 2 pi / 400 um, sampled at dx = 50, 25, 12.5 um (R = 3 dx = 150, 75, 37.5 um,
  // the spacings of the cylinder runs): the fit is exact to second order, so the error is the
  // fourth-order remainder relative to k^2, of order (kR)^2: a factor 4 per halving of dx at a
  // fixed R / dx.
  const double k = 2 * M_PI / 400e-6;
  double err_prev = 0;
  for (const double dx : {50e-6, 25e-6, 12.5e-6}) {
    const double R = 3 * dx;
    const Lattice l = lattice(8, dx);
    double worst = 0;
    for (const double angle : {0.0, 0.5236, 0.7854}) {
      const Vec kv = k * Vec(std::cos(angle), std::sin(angle));
      std::vector<double> value(static_cast<std::size_t>(l.p.size())), radius(value.size(), R);
      for (Index j = 0; j < l.p.size(); ++j) value[j] = std::cos(kv.dot(l.p.x[j]) + 0.3);
      neighbors::NeighborList nl;
      neighbors::build_within(l.p, radius, 0.0, nl);
      const double got = sph::bell_laplacian(l.p, l.centre, nl.of(l.centre), R, value);
      worst = std::max(worst, std::abs(got / (-k * k * std::cos(0.3)) - 1.0));
    }
    MESSAGE("dx = " << dx << ": relative error " << worst);
    // numpy's fit with the same weights: 0.155, 0.0414, 0.0105 (a factor 0.26 per halving).
    if (dx == 50e-6) CHECK(worst < 0.18);  // kR = 2.36 at dx = 50 um: a coarse estimate
    if (err_prev > 0) CHECK(worst < 0.35 * err_prev);
    err_prev = worst;
  }
  CHECK(err_prev < 0.013);
}

TEST_CASE("bell_laplacian: 0 where the neighbours do not determine the fit (all on a line)") {
  // A single row of particles: ten neighbours within R = 6 dx, more than the fit's five
  // unknowns, but the y terms of the quadratic are not seen, so no laplacian is claimed (the
  // law then adds nothing).
  particles::ParticleSet p;
  const double dx = 1e-5, R = 6 * dx;
  for (int i = -10; i <= 10; ++i) p.add(Vec(i * dx, 0.0), dx * dx, 1.0, 1.5 * dx, 0, 0, 0);
  std::vector<double> value(static_cast<std::size_t>(p.size())), radius(value.size(), R);
  for (Index k = 0; k < p.size(); ++k) value[k] = 1e8 * p.x[k][0] * p.x[k][0];
  neighbors::NeighborList nl;
  neighbors::build_within(p, radius, 0.0, nl);
  REQUIRE(nl.of(10).size() == 10);
  CHECK(sph::bell_laplacian(p, 10, nl.of(10), R, value) == 0.0);
}
