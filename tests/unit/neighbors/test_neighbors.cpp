// The kd-tree neighbour lists equal brute force, on random sets with varying h, on a lattice
// (many exactly equal distances at the cut-off) and with periodic ghost images.
#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <set>
#include <tuple>

#include "gransph/boundary/periodic.hpp"
#include "gransph/neighbors/neighbor_list.hpp"
#include "gransph/particles/particle_set.hpp"

using namespace gransph;

namespace {

void require_equal(const neighbors::NeighborList& a, const neighbors::NeighborList& b) {
  REQUIRE(a.n_query() == b.n_query());
  REQUIRE(a.offsets == b.offsets);
  REQUIRE(a.index == b.index);
}

}  // namespace

TEST_CASE("kd-tree lists equal brute force on random particles with varying h and groups") {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  particles::ParticleSet p;
  for (int i = 0; i < 3000; ++i)
    p.add(Vec(u(rng), 0.5 * u(rng)), 1.0, 1.0, 0.01 + 0.02 * u(rng), 0, 0, i % 7 == 0 ? 1 : 0);
  const neighbors::SearchRadius r{2.0, 0.004};
  const auto kd = neighbors::build_kdtree(p, r);
  const auto bf = neighbors::build_brute_force(p, r);
  require_equal(kd, bf);
  CHECK(kd.n_pairs() > 3000 * 10);
  // Symmetry: j in list(i) iff i in list(j).
  for (Index i = 0; i < p.n_real; ++i)
    for (auto j : kd.of(i)) {
      auto l = kd.of(j);
      CHECK(std::binary_search(l.begin(), l.end(), static_cast<std::int32_t>(i)));
    }
}

TEST_CASE("kd-tree lists equal brute force on a lattice") {
  particles::ParticleSet p;
  const double dx = 1e-3;
  for (int j = 0; j < 40; ++j)
    for (int i = 0; i < 50; ++i) p.add(Vec(i * dx, j * dx), 1.0, 1.0, 1.3 * dx, 0, 0, 0);
  // Support 2.6 dx: between lattice distances, so round-off cannot move a pair across it.
  const neighbors::SearchRadius r{2.0, 0.0};
  const auto kd = neighbors::build_kdtree(p, r);
  require_equal(kd, neighbors::build_brute_force(p, r));
  // An interior particle has the lattice points with i^2 + j^2 < 6.76: 20.
  const Index mid = 20 * 50 + 25;
  CHECK(kd.of(mid).size() == 20);
  // With a skin of 0.5 dx (radius 3.1 dx): i^2 + j^2 < 9.61 adds (+-2, +-2), (+-3, 0), (0, +-3): 28.
  CHECK(neighbors::build_kdtree(p, {2.0, 0.5 * dx}).of(mid).size() == 28);
}

TEST_CASE("periodic ghosts: lists with images equal brute force and see across the face") {
  particles::ParticleSet p;
  const double dx = 1e-3;
  for (int j = 0; j < 10; ++j)
    for (int i = 0; i < 30; ++i) p.add(Vec((i + 0.5) * dx, (j + 0.5) * dx), 1.0, 1.0, 1.3 * dx, 0, 0, 0);
  std::vector<boundary::Periodic> faces{{0, 0.0, 30 * dx}, {1, 0.0, 10 * dx}};
  boundary::make_ghosts(p, faces, 3.2 * dx);
  CHECK(p.n_ghost() > 0);
  const neighbors::SearchRadius r{2.0, 0.2 * dx};
  const auto kd = neighbors::build_kdtree(p, r);
  require_equal(kd, neighbors::build_brute_force(p, r));
  // Doubly periodic lattice: every particle, corners included, has the interior count (20).
  const auto full = neighbors::build_kdtree(p, {2.0, 0.0});
  for (Index i = 0; i < p.n_real; ++i) CHECK(full.of(i).size() == 20);
  // Ghost images sit exactly one period away from their sources.
  auto is_shift = [](double d, double L) { return std::abs(d) < 1e-15 || std::abs(std::abs(d) - L) < 1e-15; };
  for (Index k = 0; k < p.n_ghost(); ++k) {
    const Vec d = p.x[p.n_real + k] - p.x[p.ghost_source[k]];
    CHECK(is_shift(d[0], 30 * dx));
    CHECK(is_shift(d[1], 10 * dx));
    CHECK(d.norm() > 5 * dx);
  }
}

TEST_CASE("periodic ghosts: a cell narrower than the band has images beyond the next period") {
  // A strip 1, 2 or 3 columns wide against a band of 3.2 dx: with one image a side a particle
  // missed the neighbours two or more periods away (a 0.5 mm strip under a 1.5 mm support gave
  // sigma_xx = -4.9 MPa where strips of 1 and 5 mm agree at +2.2 MPa).
  const double dx = 1e-3;
  for (const int columns : {1, 2, 3}) {
    CAPTURE(columns);
    particles::ParticleSet p;
    for (int j = 0; j < 10; ++j)
      for (int i = 0; i < columns; ++i) p.add(Vec((i + 0.5) * dx, (j + 0.5) * dx), 1.0, 1.0, 1.3 * dx, 0, 0, 0);
    const double L = columns * dx;
    boundary::make_ghosts(p, {{0, 0.0, L}, {1, 0.0, 10 * dx}}, 3.2 * dx);
    const neighbors::SearchRadius r{2.0, 0.2 * dx};
    require_equal(neighbors::build_kdtree(p, r), neighbors::build_brute_force(p, r));
    // Every particle sees the infinite lattice: the interior count, 20.
    const auto full = neighbors::build_kdtree(p, {2.0, 0.0});
    for (Index i = 0; i < p.n_real; ++i) CHECK(full.of(i).size() == 20);
    // Each image a whole number of periods from its source, none twice.
    std::set<std::tuple<Index, long, long>> seen;
    for (Index k = 0; k < p.n_ghost(); ++k) {
      const Vec d = p.x[p.n_real + k] - p.x[p.ghost_source[k]];
      const long a = std::lround(d[0] / L), b = std::lround(d[1] / (10 * dx));
      CHECK(std::abs(d[0] - a * L) < 1e-15);
      CHECK(std::abs(d[1] - b * 10 * dx) < 1e-15);
      CHECK(seen.insert({p.ghost_source[k], a, b}).second);
    }
  }
}

TEST_CASE("periodic wrap brings particles back into the cell") {
  particles::ParticleSet p;
  p.add(Vec(1.25, 0.0), 1, 1, 0.1, 0, 0, 0);
  p.add(Vec(-0.25, 0.0), 1, 1, 0.1, 0, 0, 0);
  boundary::wrap(p, {{0, 0.0, 1.0}});
  CHECK(p.x[0][0] == doctest::Approx(0.25));
  CHECK(p.x[1][0] == doctest::Approx(0.75));
}

TEST_CASE("pair ids: both entries of a pair share one id, each id belongs to exactly one pair") {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  particles::ParticleSet p;
  for (int i = 0; i < 1500; ++i) p.add(Vec(u(rng), u(rng)), 1.0, 1.0, 0.02, 0, 0, 0);
  boundary::make_ghosts(p, {{0, 0.0, 1.0}}, 0.05);  // ghosts appear in one row only
  const auto nl = neighbors::build_kdtree(p, {2.0, 0.005});
  std::vector<int> uses(static_cast<std::size_t>(nl.n_unique_pairs()), 0);
  for (Index i = 0; i < nl.n_query(); ++i)
    for (Index k = nl.offsets[i]; k < nl.offsets[i + 1]; ++k) {
      const Index j = nl.index[k];
      const auto id = nl.pair[k];
      REQUIRE(id >= 0);
      REQUIRE(id < nl.n_unique_pairs());
      ++uses[static_cast<std::size_t>(id)];
      if (j < p.n_real) {  // the partner entry (j, i) carries the same id
        const auto row = nl.of(j);
        const auto it = std::lower_bound(row.begin(), row.end(), static_cast<std::int32_t>(i));
        REQUIRE(it != row.end());
        CHECK(nl.pair[nl.offsets[j] + (it - row.begin())] == id);
      }
    }
  for (Index k = 0; k < nl.n_unique_pairs(); ++k) CHECK((uses[k] == 2 || uses[k] == 1));
  CHECK(2 * nl.n_unique_pairs() > nl.n_pairs());
}
