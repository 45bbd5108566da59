#include "gransph/particles/particle_set.hpp"

#include <cassert>

#include "gransph/core/parallel.hpp"

namespace gransph::particles {

double* StateBlock::field(const std::string& n) {
  for (std::size_t k = 0; k < names.size(); ++k)
    if (names[k] == n) return fields[k].data();
  return nullptr;
}

const double* StateBlock::field(const std::string& n) const { return const_cast<StateBlock*>(this)->field(n); }

Index ParticleSet::add(const Vec& pos, double mass, double density, double smoothing, int body_id, int mat_id,
                       int group_id) {
  assert(n_ghost() == 0);
  x.push_back(pos);
  v.push_back(Vec::Zero());
  a.push_back(Vec::Zero());
  m.push_back(mass);
  rho.push_back(density);
  h.push_back(smoothing);
  e.push_back(0.0);
  stress.push_back(Mat3::Zero());
  body.push_back(body_id);
  material.push_back(mat_id);
  group.push_back(group_id);
  flags.push_back(0);
  n_real = size();
  return n_real - 1;
}

void ParticleSet::resize(Index n) {
  const auto s = static_cast<std::size_t>(n);
  x.resize(s);
  v.resize(s);
  a.resize(s);
  m.resize(s);
  rho.resize(s);
  h.resize(s);
  e.resize(s);
  stress.resize(s);
  body.resize(s);
  material.resize(s);
  group.resize(s);
  flags.resize(s);
}

void ParticleSet::clear_ghosts() {
  resize(n_real);
  ghost_source.clear();
  ghost_transform.clear();
}

void ParticleSet::add_ghost(Index source, const GhostTransform& t) {
  ghost_source.push_back(source);
  ghost_transform.push_back(t);
  resize(size() + 1);
}

void ParticleSet::refresh_ghosts() {
  parallel_for(n_ghost(), [&](Index k) {
    const Index g = n_real + k, s = ghost_source[k];
    const GhostTransform& t = ghost_transform[k];
    x[g] = t.Q * x[s] + t.shift;
    v[g] = t.Q * v[s];
    a[g] = t.Q * a[s];
    const Mat3 Q3 = embed_rotation(t.Q);
    stress[g] = Q3 * stress[s] * Q3.transpose();
    m[g] = m[s];
    rho[g] = rho[s];
    h[g] = h[s];
    e[g] = e[s];
    body[g] = body[s];
    material[g] = material[s];
    group[g] = group[s];
    flags[g] = static_cast<std::uint8_t>(flags[s] | kGhost);
  });
}

}  // namespace gransph::particles
