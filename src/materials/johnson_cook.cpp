#include "gransph/materials/johnson_cook.hpp"

#include <cmath>

#include "gransph/materials/law_parameters.hpp"

namespace gransph::materials {

JohnsonCook::JohnsonCook(const Params& p)
    : J2Law(J2Plasticity(p.density, p.youngs_modulus, p.poisson_ratio,
                         J2Plasticity::Heat{p.taylor_quinney, p.specific_heat, p.initial_temperature}, p.eos)),
      p_(p) {
  throw_violation(check_parameters<JohnsonCook>(p));
}

JohnsonCook::FlowAt JohnsonCook::flow_at(double temperature, double strain_rate) const {
  const double rate = std::max(strain_rate / p_.reference_strain_rate, 1.0);
  const double homologous =
      std::clamp((temperature - p_.room_temperature) / (p_.melting_temperature - p_.room_temperature), 0.0, 1.0);
  return {p_.a, p_.b, p_.n, (1.0 + p_.c * std::log(rate)) * (1.0 - std::pow(homologous, p_.m))};
}

}  // namespace gransph::materials
