#include "gransph/materials/j2_plasticity.hpp"

#include "gransph/materials/require.hpp"

namespace gransph::materials {

J2Plasticity::J2Plasticity(double density, double youngs_modulus, double poisson_ratio, const std::optional<Heat>& heat,
                           const std::optional<MieGruneisen>& eos)
    : rho0_(density), heat_(heat.value_or(Heat{})), eos_(eos) {
  // The laws check these through their tables; rho0 of an EOS is not a key (the reader sets it
  // to the density), so a law built from code is checked here.
  if (eos) require_param(eos->rho0 > 0, "eos_density", eos->rho0, "> 0 (kg/m^3)");
  G_ = youngs_modulus / (2.0 * (1.0 + poisson_ratio));
  K_ = youngs_modulus / (3.0 * (1.0 - 2.0 * poisson_ratio));
}

}  // namespace gransph::materials
