#pragma once
// Neighbour lists in compressed sparse rows, built by a nanoflann kd-tree that reads the particle
// positions in place, or by brute force (tests). Particle i's neighbours are
// index[offsets[i] .. offsets[i+1]), sorted ascending, self excluded, same interaction group only.
// A pair is listed when |x_i - x_j| < support * (h_i + h_j)/2 + skin, which is symmetric in i, j.
// With a contact radius, pairs of different groups closer than contact_radius + skin go to a
// second list (contact_offsets, contact_index; same layout, sorted): the contact candidates.
#include <cstdint>
#include <span>
#include <vector>

#include "gransph/core/types.hpp"

namespace gransph::particles {
struct ParticleSet;
}

namespace gransph::neighbors {

struct NeighborList {
  std::vector<Index> offsets;       ///< size n_query + 1
  std::vector<std::int32_t> index;  ///< neighbour indices (may point at ghosts)
  // Unordered pairs, for terms symmetric in i and j that are computed once per pair: the pair
  // {i, j} is owned by row min(i, j) (a ghost always has the larger index). Row i owns its
  // entries [upper[i], offsets[i+1]), whose pair ids are first_pair[i], first_pair[i] + 1, ...
  std::vector<Index> upper;            ///< first entry of row i with index > i
  std::vector<Index> first_pair;       ///< pair id of entry upper[i]; size n_query + 1
  std::vector<std::int32_t> pair;      ///< pair id of every entry
  std::vector<Index> contact_offsets;  ///< size n_query + 1 (empty without contact)
  std::vector<std::int32_t> contact_index;
  /// Per-thread scratch of the builder, kept so that a rebuild reuses its memory.
  std::vector<std::vector<std::int32_t>> build_buffers, contact_buffers;
  std::span<const std::int32_t> of(Index i) const {
    return {index.data() + offsets[i], static_cast<std::size_t>(offsets[i + 1] - offsets[i])};
  }
  std::span<const std::int32_t> contacts_of(Index i) const {
    if (contact_offsets.empty()) return {};
    return {contact_index.data() + contact_offsets[i],
            static_cast<std::size_t>(contact_offsets[i + 1] - contact_offsets[i])};
  }
  Index n_query() const { return offsets.empty() ? 0 : static_cast<Index>(offsets.size()) - 1; }
  Index n_pairs() const { return static_cast<Index>(index.size()); }  ///< entries (ordered pairs)
  Index n_unique_pairs() const { return first_pair.empty() ? 0 : first_pair.back(); }
};

/// Search settings: kernel support in units of h, and the skin (m) added to the search radius.
struct SearchRadius {
  double support = 2.0;
  double skin = 0.0;
  double contact_radius = 0.0;  ///< m; 0: no contact list
};

/// Lists for the real particles [0, p.n_real) against all particles (reals and ghosts) with the
/// kd-tree. Parallel over queries (OpenMP); the result does not depend on the thread count.
NeighborList build_kdtree(const particles::ParticleSet& p, const SearchRadius& r);
/// The same, rebuilding `out` in place (its storage is reused: no allocation in steady state).
void build_kdtree(const particles::ParticleSet& p, const SearchRadius& r, NeighborList& out);

/// Lists for a second kernel sum of its own radius (the nonlocal average of a state variable):
/// row i (a real particle) holds the particles j != i of i's group with radius[j] > 0 closer
/// than radius[i] + skin, sorted; empty where radius[i] <= 0. `radius` has an entry per particle,
/// ghosts included. Only offsets and index are filled (no pair ids, no contact list).
void build_within(const particles::ParticleSet& p, const std::vector<double>& radius, double skin, NeighborList& out);

/// The same lists by an O(N^2) scan: the reference for tests.
NeighborList build_brute_force(const particles::ParticleSet& p, const SearchRadius& r);

}  // namespace gransph::neighbors
