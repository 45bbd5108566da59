#pragma once
// Translational periodicity along a coordinate axis through ghost images. Real particles are
// wrapped into [lower, upper) when the neighbour lists are rebuilt; each real particle within
// `band` of a face gets an image shifted by the period onto the other side (corner images
// follow from applying the axes in turn to reals and earlier ghosts).
#include <vector>

#include "gransph/particles/particle_set.hpp"

namespace gransph::boundary {

struct Periodic {
  int axis = 0;         ///< 0 = x, 1 = y
  double lower = 0.0;   ///< m
  double upper = 0.0;   ///< m
  double period() const { return upper - lower; }
};

/// Wrap the real particles into the periodic cells.
void wrap(particles::ParticleSet& p, const std::vector<Periodic>& faces);

/// Replace all ghosts by images of the particles within `band` (m) of each periodic face, then
/// fill them from their sources.
void make_ghosts(particles::ParticleSet& p, const std::vector<Periodic>& faces, double band);

}  // namespace gransph::boundary
