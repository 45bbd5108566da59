// Geometry builders: particle counts and areas.
#include <doctest/doctest.h>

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
