#include "gransph/materials/von_mises.hpp"

#include <cmath>

#include "gransph/materials/law_parameters.hpp"

namespace gransph::materials {

VonMises::VonMises(const Params& p)
    : J2Law(J2Plasticity(p.density, p.youngs_modulus, p.poisson_ratio, std::nullopt, p.eos)), p_(p) {
  throw_violation(check_parameters<VonMises>(p));
}

}  // namespace gransph::materials
