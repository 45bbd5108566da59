#include "gransph/materials/zerilli_armstrong.hpp"

#include <cmath>

#include "gransph/materials/law_parameters.hpp"

namespace gransph::materials {

ZerilliArmstrong::ZerilliArmstrong(const Params& p)
    : J2Law(J2Plasticity(p.density, p.youngs_modulus, p.poisson_ratio,
                         J2Plasticity::Heat{p.taylor_quinney, p.specific_heat, p.initial_temperature}, p.eos)),
      p_(p) {
  throw_violation(check_parameters<ZerilliArmstrong>(p));
}

ZerilliArmstrong::FlowAt ZerilliArmstrong::flow_at(double temperature, double strain_rate) const {
  const double rate = std::max(strain_rate / p_.reference_strain_rate, 1.0);
  const double f = std::exp(-p_.c3 * temperature + p_.c4 * temperature * std::log(rate));
  return {p_.c1, p_.c2, f, p_.c5, p_.c2 * f};
}

}  // namespace gransph::materials
