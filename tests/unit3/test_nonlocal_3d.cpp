// The gradient form's laplacian in 3D (sph::bell_laplacian fits 9 unknowns there): exact for a
// quadratic field at a cubic lattice's centre and corner, 0 for a linear one.
#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "gransph/neighbors/neighbor_list.hpp"
#include "gransph/particles/particle_set.hpp"
#include "gransph/sph/nonlocal.hpp"

using namespace gransph;

TEST_CASE("bell_laplacian (3D): a quadratic exact and a linear field 0 at a cubic lattice's centre and corner") {
  const double dx = 1e-5, R = 3 * dx;
  particles::ParticleSet p;
  Index centre = 0;
  const int n = 5;
  for (int k = -n; k <= n; ++k)
    for (int j = -n; j <= n; ++j)
      for (int i = -n; i <= n; ++i) {
        const Index q = p.add(Vec(i * dx, j * dx, k * dx), dx * dx * dx, 1.0, 1.5 * dx, 0, 0, 0);
        if (i == 0 && j == 0 && k == 0) centre = q;
      }
  std::vector<double> radius(static_cast<std::size_t>(p.size()), R), quad(radius.size()), lin(radius.size());
  for (Index q = 0; q < p.size(); ++q) {
    const Vec& x = p.x[q];
    // laplacian = 2 (3 - 1 + 2) = 8 (1/m^2 after the 1e8)
    quad[q] = 1e8 * (3 * x[0] * x[0] - x[1] * x[1] + 2 * x[2] * x[2] + x[0] * x[1] - 4 * x[1] * x[2]) + 1e3 * x[2];
    lin[q] = 1.0 + 2e3 * x[0] - 5e3 * x[1] + 3e3 * x[2];
  }
  neighbors::NeighborList nl;
  neighbors::build_within(p, radius, 0.0, nl);
  for (const Index i : {centre, Index{0}}) {
    CHECK(sph::bell_laplacian(p, i, nl.of(i), R, quad) == doctest::Approx(8e8).epsilon(1e-9));
    CHECK(std::abs(sph::bell_laplacian(p, i, nl.of(i), R, lin)) < 1e-2);
  }
}
