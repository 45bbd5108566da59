#pragma once
// The list of laws a case file can name. A body's law is visited once per step (std::visit) and
// the per-particle loop is a template on the law: no virtual call per particle or pair.
#include <string>
#include <variant>

#include "gransph/materials/elastic.hpp"

namespace gransph::materials {

using Law = std::variant<Elastic>;

struct Material {
  std::string name;
  Law law;
  double density() const {
    return std::visit([](const auto& l) { return l.params().density; }, law);
  }
};

}  // namespace gransph::materials

#include "gransph/particles/particle_set.hpp"

namespace gransph::materials {

/// The law's State of particle i, gathered from the particle set (stress here; laws with
/// internal variables add theirs from the body's StateBlock).
template <class Law>
typename Law::State load_state(const Law&, const particles::ParticleSet& p, Index i) {
  typename Law::State s;
  s.stress = p.stress[static_cast<std::size_t>(i)];
  return s;
}

/// Scatter a State back into the particle set.
template <class Law>
void store_state(const Law&, particles::ParticleSet& p, Index i, const typename Law::State& s) {
  p.stress[static_cast<std::size_t>(i)] = s.stress;
}

}  // namespace gransph::materials
