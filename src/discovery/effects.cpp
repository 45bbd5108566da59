#include "gransph/discovery/effects.hpp"

#include <stdexcept>

#include "gransph/core/error.hpp"
#include "gransph/materials/material.hpp"

namespace gransph::discovery {

// Each off value removes its term exactly (Gailly & Espinosa 2001 numbering):
//   relaxation_time = 0: the Duvaut-Lions blend (eqs. 27-29) returns the rate-independent stress;
//   h_mu = 0: h(mu) = 0 in eq. 10, mu stays mu(0);  h_beta = 0: beta = 0 in eq. 14, M1 = P;
//   cohesion_a = 0: c(eta) = 0 in eq. 8;  e2 = nu2 = 0: E = E(1), nu = nu(1) for every eta in eq. 3;
//   cap_n = 0: the eta^n factor of p_c in eq. 23 is 1;
//   copper c3 = 0: exp(-c3 T) = 1 (no thermal softening); c4 = 0: no rate term (Table 5).
// Parameters of a term's form that no value switches off are not fitted with it as companions:
// b of mu_s(eta) fitted with friction evolution absorbed a change of s* outside the registry (the
// workflow then ended "consistent" with the wrong terms), and B of p_c(eta) absorbed cap
// hardening's eta^n (the (n, B) refit went to n = 0 with a better chi2 than the truth's).
namespace {

using materials::AnandGu;
using materials::ZerilliArmstrong;
using AG = AnandGu::Params;
using ZA = ZerilliArmstrong::Params;

/// A parameter of a term of the law L, named by its Params member: the name and unit are its row's
/// in L's table. [lower, upper] is the search range of the effect, which must lie in the row's
/// physical range, as must the off value 0 that removes the term (every term of the registry is).
template <class L>
EffectParameter parameter(double L::Params::*member, double lower, double upper, Scale scale) {
  const auto* row = materials::row_of(L::parameters, member);
  if (!row || !row->range.contains(lower) || !row->range.contains(upper) || !row->range.contains(0.0))
    throw std::logic_error("effects: a search range outside its parameter's bounds (" +
                           std::string(row ? row->name : "a member not in the table") + ")");
  EffectParameter p;
  p.fit = FitParameter{std::string(row->name), lower, upper, scale};
  p.off = 0.0;
  p.unit = std::string(row->unit);
  return p;
}

template <class L>
Effect one(const char* name, const char* meaning, double L::Params::*member, double lower, double upper, Scale scale) {
  return Effect{
      std::string(name), std::string(L::model), std::string(meaning), {parameter<L>(member, lower, upper, scale)}};
}

/// Another parameter of the term.
template <class L>
Effect and_(Effect e, double L::Params::*member, double lower, double upper, Scale scale) {
  e.parameters.push_back(parameter<L>(member, lower, upper, scale));
  return e;
}

}  // namespace

const std::vector<Effect>& effects() {
  static const std::vector<Effect> all = {
      one<AnandGu>(
          "rate_dependence",
          "Duvaut-Lions viscoplasticity: the stress relaxes to the yield surface over the time T_R (eqs. 27-29)",
          &AG::relaxation_time, 1e-11, 1e-7, Scale::log),
      one<AnandGu>("friction_evolution",
                   "the friction coefficient hardens from mu(0) towards mu_s(eta) with plastic shear (eqs. 9-11)",
                   &AG::h_mu, 10.0, 3000.0, Scale::log),
      one<AnandGu>(
          "dilatancy",
          "non-associated flow: the layer dilates (mu > mu_cv) or contracts (mu < mu_cv) as it shears (eqs. 12-14)",
          &AG::h_beta, 0.0, 5.0, Scale::linear),
      one<AnandGu>("cohesion", "a density-dependent cohesion c(eta) adds to the frictional strength (eq. 8)",
                   &AG::cohesion_a, 0.0, 100e6, Scale::linear),
      and_<AnandGu>(one<AnandGu>("density_elasticity",
                                 "the Young's modulus and Poisson's ratio vary with the relative density (eq. 3)",
                                 &AG::e2, 0.0, 8.0, Scale::linear),
                    &AG::nu2, 0.0, 0.8, Scale::linear),
      one<AnandGu>("cap_hardening",
                   "the consolidation pressure p_c(eta) rises faster with density through the factor eta^n (eq. 23)",
                   &AG::cap_n, 0.0, 10.0, Scale::linear),
      one<ZerilliArmstrong>("thermal_softening",
                            "the flow stress of copper falls with the temperature of adiabatic heating (Table 5, C3)",
                            &ZA::c3, 0.0, 0.01, Scale::linear),
      one<ZerilliArmstrong>("rate_sensitivity",
                            "the flow stress of copper rises with the logarithm of the strain rate (Table 5, C4)",
                            &ZA::c4, 0.0, 5e-4, Scale::linear),
  };
  return all;
}

const Effect& effect(const std::string& name) {
  std::string known;
  for (const auto& e : effects()) {
    if (e.name == name) return e;
    known += (known.empty() ? "" : ", ") + e.name;
  }
  throw InputError("unknown effect '" + name + "' (effects: " + known + ")");
}

}  // namespace gransph::discovery
