#include "gransph/discovery/effects.hpp"

#include <limits>

#include "gransph/core/error.hpp"

namespace gransph::discovery {

// Each off value removes its term exactly (Gailly & Espinosa 2001 numbering):
//   relaxation_time = 0: the Duvaut-Lions blend (eqs. 27-29) returns the rate-independent stress;
//   h_mu = 0: h(mu) = 0 in eq. 10, mu stays mu(0);  h_beta = 0: beta = 0 in eq. 14, M1 = P;
//   cohesion_a = 0: c(eta) = 0 in eq. 8;  e2 = nu2 = 0: E = E(1), nu = nu(1) for every eta in eq. 3;
//   cap_n = 0: the eta^n factor of p_c in eq. 23 is 1;
// Companions (fitted with their term, never switched): b of mu_s(eta) (eq. 11) with friction
// evolution, B of p_c(eta) (eq. 23) with cap hardening.
//   copper c3 = 0: exp(-c3 T) = 1 (no thermal softening); c4 = 0: no rate term (Table 5).
namespace {

Effect one(const char* name, const char* law, const char* meaning, const char* parameter, double lower, double upper,
           Scale scale, const char* unit) {
  Effect e;
  e.name = name;
  e.law = law;
  e.meaning = meaning;
  EffectParameter p;
  p.fit.name = parameter;
  p.fit.lower = lower;
  p.fit.upper = upper;
  p.fit.scale = scale;
  p.off = 0.0;  // every term of the registry is removed by a zero (above)
  p.unit = unit;
  e.parameters.push_back(p);
  return e;
}

/// Another parameter of the term: switched (off = 0) or a companion (off = NaN).
Effect and_(Effect e, const char* parameter, double lower, double upper, Scale scale, const char* unit, bool switched) {
  EffectParameter p;
  p.fit.name = parameter;
  p.fit.lower = lower;
  p.fit.upper = upper;
  p.fit.scale = scale;
  p.off = switched ? 0.0 : std::numeric_limits<double>::quiet_NaN();
  p.unit = unit;
  e.parameters.push_back(p);
  return e;
}

}  // namespace

const std::vector<Effect>& effects() {
  static const std::vector<Effect> all = {
      one("rate_dependence", "anand_gu",
          "Duvaut-Lions viscoplasticity: the stress relaxes to the yield surface over the time T_R (eqs. 27-29)",
          "relaxation_time", 1e-11, 1e-7, Scale::log, "s"),
      and_(one("friction_evolution", "anand_gu",
               "the friction coefficient hardens from mu(0) towards mu_s(eta) with plastic shear (eqs. 9-11)", "h_mu",
               10.0, 3000.0, Scale::log, "1"),
           "b", 0.0, 0.3, Scale::linear, "1", false),
      one("dilatancy", "anand_gu",
          "non-associated flow: the layer dilates (mu > mu_cv) or contracts (mu < mu_cv) as it shears (eqs. 12-14)",
          "h_beta", 0.0, 5.0, Scale::linear, "1"),
      one("cohesion", "anand_gu", "a density-dependent cohesion c(eta) adds to the frictional strength (eq. 8)",
          "cohesion_a", 0.0, 100e6, Scale::linear, "Pa"),
      and_(one("density_elasticity", "anand_gu",
               "the Young's modulus and Poisson's ratio vary with the relative density (eq. 3)", "e2", 0.0, 8.0,
               Scale::linear, "1"),
           "nu2", 0.0, 0.8, Scale::linear, "1", true),
      and_(one("cap_hardening", "anand_gu",
               "the consolidation pressure p_c(eta) rises faster with density through the factor eta^n (eq. 23)",
               "cap_n", 0.0, 10.0, Scale::linear, "1"),
           "cap_b", 1e8, 2e9, Scale::log, "Pa", false),
      one("thermal_softening", "zerilli_armstrong",
          "the flow stress of copper falls with the temperature of adiabatic heating (Table 5, C3)", "c3", 0.0, 0.01,
          Scale::linear, "1/K"),
      one("rate_sensitivity", "zerilli_armstrong",
          "the flow stress of copper rises with the logarithm of the strain rate (Table 5, C4)", "c4", 0.0, 5e-4,
          Scale::linear, "1/K"),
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
