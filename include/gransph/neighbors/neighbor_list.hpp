#pragma once
// Neighbour lists in compressed sparse rows, built by a nanoflann kd-tree that reads the particle
// positions in place, or by brute force (tests). Particle i's neighbours are
// index[offsets[i] .. offsets[i+1]), sorted ascending, self excluded, same interaction group only.
// A pair is listed when |x_i - x_j| < support * (h_i + h_j)/2 + skin, which is symmetric in i, j.
#include <cstdint>
#include <span>
#include <vector>

#include "gransph/core/types.hpp"

namespace gransph::particles { struct ParticleSet; }

namespace gransph::neighbors {

struct NeighborList {
  std::vector<Index> offsets;          ///< size n_query + 1
  std::vector<std::int32_t> index;     ///< neighbour indices (may point at ghosts)
  std::span<const std::int32_t> of(Index i) const {
    return {index.data() + offsets[i], static_cast<std::size_t>(offsets[i + 1] - offsets[i])};
  }
  Index n_query() const { return offsets.empty() ? 0 : static_cast<Index>(offsets.size()) - 1; }
  Index n_pairs() const { return static_cast<Index>(index.size()); }
};

/// Search settings: kernel support in units of h, and the skin (m) added to the search radius.
struct SearchRadius {
  double support = 2.0;
  double skin = 0.0;
};

/// Lists for the real particles [0, p.n_real) against all particles (reals and ghosts) with the
/// kd-tree. Parallel over queries (OpenMP); the result does not depend on the thread count.
NeighborList build_kdtree(const particles::ParticleSet& p, const SearchRadius& r);

/// The same lists by an O(N^2) scan: the reference for tests.
NeighborList build_brute_force(const particles::ParticleSet& p, const SearchRadius& r);

}  // namespace gransph::neighbors
