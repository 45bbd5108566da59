#include "gransph/boundary/periodic.hpp"

#include <cmath>

namespace gransph::boundary {

void wrap(particles::ParticleSet& p, const std::vector<Periodic>& faces) {
  for (const auto& f : faces) {
    const double L = f.period();
    for (Index i = 0; i < p.n_real; ++i) {
      double& c = p.x[i][f.axis];
      if (c < f.lower || c >= f.upper) c -= L * std::floor((c - f.lower) / L);
    }
  }
}

void make_ghosts(particles::ParticleSet& p, const std::vector<Periodic>& faces, double band) {
  p.clear_ghosts();
  for (const auto& f : faces) {
    const Index n_now = p.size();  // reals and the ghosts of earlier axes
    for (Index i = 0; i < n_now; ++i) {
      const double c = p.x[i][f.axis];
      const Index src = i < p.n_real ? i : p.ghost_source[i - p.n_real];
      particles::GhostTransform base;
      if (i >= p.n_real) base = p.ghost_transform[i - p.n_real];
      for (const double sgn : {1.0, -1.0}) {
        const bool near = sgn > 0 ? c < f.lower + band : c >= f.upper - band;
        if (!near) continue;
        particles::GhostTransform t = base;
        t.shift[f.axis] += sgn * f.period();
        p.add_ghost(src, t);
        // Position now, so that later axes can test it for corner images.
        p.x.back() = t.Q * p.x[src] + t.shift;
      }
    }
  }
  p.refresh_ghosts();
}

}  // namespace gransph::boundary
