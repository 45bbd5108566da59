// Geometry builders: particle counts and areas.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include "gransph/particles/geometry.hpp"

using namespace gransph;
using namespace gransph::particles;

namespace {
double total_area(const std::vector<LatticePoint>& pts) {
  double a = 0;
  for (const auto& p : pts) a += p.area;
  return a;
}
}  // namespace

TEST_CASE("square-lattice annulus reproduces PySPH's rings: 8796 particles per ring") {
  // PySPH 1.0b1 examples/solid_mech/rings.py prints 17,592 particles for its two rings.
  CHECK(fill(Annulus{Vec(0, 0), 0.03, 0.04}, 0.5e-3, Lattice::square).size() == 8796);
  CHECK(fill(Annulus{Vec(0.082, 0), 0.03, 0.04}, 0.5e-3, Lattice::square).size() == 8796);
}

TEST_CASE("rectangle: n_x n_y particles covering the area exactly") {
  const auto pts = fill(Rectangle{Vec(0, 0), Vec(0.02, 0.01)}, 1e-3, Lattice::square);
  CHECK(pts.size() == 200);
  CHECK(total_area(pts) == doctest::Approx(2e-4).epsilon(1e-12));
  CHECK(pts.front().x[0] == doctest::Approx(0.5e-3));
}

TEST_CASE("polar lattice: areas sum to the exact area of annuli, sectors and discs") {
  const double pi = std::numbers::pi;
  for (const Shape& s : {Shape(Annulus{Vec(1, 2), 3e-3, 4.5e-3}), Shape(Disc{Vec(0, 0), 5e-3}),
                         Shape(AnnularSector{Vec(0, 0), 2e-3, 6e-3, 0.0, pi / 12})}) {
    const auto pts = fill(s, 0.25e-3, Lattice::polar);
    CHECK(total_area(pts) == doctest::Approx(area(s)).epsilon(1e-12));
  }
  // Every point of a sector lies inside it.
  for (const auto& p : fill(AnnularSector{Vec(0, 0), 2e-3, 6e-3, 0.1, 0.6}, 0.25e-3, Lattice::polar)) {
    const double r = p.x.norm(), t = std::atan2(p.x[1], p.x[0]);
    CHECK(r > 2e-3);
    CHECK(r < 6e-3);
    CHECK(t > 0.1);
    CHECK(t < 0.6);
  }
}

TEST_CASE(
    "polar row phases: in [0, 1); golden rows never line up, scattered offsets lean neither way, mirrored are 0 or "
    "1/2") {
  for (const RowPhase ph : {RowPhase::aligned, RowPhase::golden, RowPhase::scattered, RowPhase::mirrored})
    for (Index k = 0; k < 200; ++k) {
      const double f = row_phase(ph, k);
      CHECK(f >= 0.0);
      CHECK(f < 1.0);
    }
  CHECK(row_phase(RowPhase::aligned, 17) == 0.5);
  // Golden: the first N starts split [0, 1) into gaps of at most three lengths, the smallest
  // above 1/(phi^2 N) (three-distance theorem): no two of the first 60 rows line up, and every
  // row is offset 1/phi (mod 1) from the one below it (the same way: chiral).
  for (Index a = 0; a < 60; ++a)
    for (Index b = a + 1; b < 60; ++b)
      CHECK(std::abs(row_phase(RowPhase::golden, a) - row_phase(RowPhase::golden, b)) > 1.0 / (2.618 * 60));
  for (Index k = 0; k < 50; ++k) {
    const double d = std::fmod(row_phase(RowPhase::golden, k + 1) - row_phase(RowPhase::golden, k) + 1.0, 1.0);
    CHECK(d == doctest::Approx(0.6180339887498949).epsilon(1e-12));
  }
  // Scattered: the offsets between neighbouring rows lean neither way: over 2000 rows the mean
  // of sin(2 pi offset) is 0 within 0.07 (4.4 sigma of a uniform offset, sigma = 1/sqrt(2 N)),
  // and the starts cover [0, 1) evenly (mean 1/2 within 0.03, 4.6 sigma).
  double lean = 0, mean = 0;
  const int N = 2000;
  for (Index k = 0; k < N; ++k) {
    lean +=
        std::sin(2 * std::numbers::pi * (row_phase(RowPhase::scattered, k + 1) - row_phase(RowPhase::scattered, k)));
    mean += row_phase(RowPhase::scattered, k);
  }
  CHECK(std::abs(lean / N) < 0.07);
  CHECK(std::abs(mean / N - 0.5) < 0.03);
  // Mirrored: every start is 0 or 1/2 (the lattice is its own mirror image about the start
  // angle), each in about half the rows (1000 +- 100 of 2000: 4.5 sigma).
  int halves = 0;
  for (Index k = 0; k < N; ++k) {
    const double f = row_phase(RowPhase::mirrored, k);
    CHECK((f == 0.0 || f == 0.5));
    halves += f == 0.5;
  }
  CHECK(std::abs(halves - N / 2) < 100);
}

TEST_CASE("polar lattice with groups = 12: the full ring is twelve rotated copies of its 30 deg sector") {
  const double pi = std::numbers::pi;
  for (const RowPhase ph : {RowPhase::aligned, RowPhase::golden, RowPhase::scattered, RowPhase::mirrored}) {
    const auto ring = fill(Annulus{Vec(0, 0), 1e-3, 2e-3}, 0.1e-3, Lattice::polar, {ph, 12});
    const auto wedge = fill(AnnularSector{Vec(0, 0), 1e-3, 2e-3, 0.0, pi / 6}, 0.1e-3, Lattice::polar, {ph, 1});
    REQUIRE(ring.size() == 12 * wedge.size());
    // Every ring point is a wedge point turned by a multiple of 30 deg, to round-off.
    double worst = 0;
    for (const auto& q : ring) {
      double t = std::atan2(q.x[1], q.x[0]);
      if (t < 0) t += 2 * pi;
      // Turned back by its wedge's turn (or the next: a point on a face belongs to either).
      double best = 1.0;
      for (const double k : {std::floor(t / (pi / 6)), std::floor(t / (pi / 6)) + 1.0}) {
        const double turn = k * (pi / 6);
        const Vec back(std::cos(-turn) * q.x[0] - std::sin(-turn) * q.x[1],
                       std::sin(-turn) * q.x[0] + std::cos(-turn) * q.x[1]);
        for (const auto& w : wedge) best = std::min(best, (w.x - back).norm());
      }
      worst = std::max(worst, best);
    }
    CHECK(worst < 1e-15);  // m
    CHECK(total_area(ring) == doctest::Approx(area(Annulus{Vec(0, 0), 1e-3, 2e-3})).epsilon(1e-12));
  }
}

TEST_CASE("depth_inside: the distance to the nearest edge, positive inside, negative outside") {
  using namespace gransph::particles;
  const Rectangle r{Vec(0.0, 0.0), Vec(4.0, 2.0)};
  CHECK(depth_inside(r, Vec(1.0, 0.5)) == doctest::Approx(0.5));  // nearest edge y = 0
  CHECK(depth_inside(r, Vec(3.5, 1.0)) == doctest::Approx(0.5));  // nearest edge x = 4
  CHECK(depth_inside(r, Vec(5.0, 1.0)) < 0.0);
  const Disc d{Vec(1.0, 1.0), 2.0};
  CHECK(depth_inside(d, Vec(1.0, 1.5)) == doctest::Approx(1.5));
  CHECK(depth_inside(d, Vec(4.0, 1.0)) == doctest::Approx(-1.0));
  const Annulus a{Vec::Zero(), 1.0, 3.0};
  CHECK(depth_inside(a, Vec(0.0, 1.25)) == doctest::Approx(0.25));  // near the bore
  CHECK(depth_inside(a, Vec(2.5, 0.0)) == doctest::Approx(0.5));    // near the outer edge
  CHECK(depth_inside(a, Vec(0.5, 0.0)) < 0.0);                      // in the bore
  // A quarter of the annulus: a point at r = 2 and 10 deg lies 2 sin(10 deg) from the edge at 0.
  const AnnularSector q{Vec::Zero(), 1.0, 3.0, 0.0, 0.5 * std::numbers::pi};
  const double t = 10.0 * std::numbers::pi / 180.0;
  CHECK(depth_inside(q, 2.0 * Vec(std::cos(t), std::sin(t))) == doctest::Approx(2.0 * std::sin(t)));
  CHECK(depth_inside(q, 2.0 * Vec(std::cos(-t), std::sin(-t))) < 0.0);  // outside the angular range
}
