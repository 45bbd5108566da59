#pragma once
// Global energy and momentum sums over the real particles.
#include <vector>

#include "gransph/core/types.hpp"

namespace gransph::analysis {

struct Energies {
  double kinetic = 0.0;   ///< sum m v^2 / 2, J (per unit thickness: J/m)
  double strain = 0.0;    ///< stored elastic energy from each law's stored_energy, J
  double internal = 0.0;  ///< sum m e - strain: heat from viscosity, artificial stress, plasticity, J
  double total() const { return kinetic + strain + internal; }
  Vec momentum = Vec::Zero();  ///< sum m v, kg m/s
};

}  // namespace gransph::analysis
