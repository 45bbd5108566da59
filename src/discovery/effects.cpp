#include "gransph/discovery/effects.hpp"


#include "gransph/core/error.hpp"

namespace gransph::discovery {

// Each off value removes its term exactly (Gailly & Espinosa 2001 numbering):
//   relaxation_time = 0: the Duvaut-Lions blend (eqs. 27-29) returns the rate-independent stress;
//   h_mu = 0: h(mu) = 0 in eq. 10, mu stays mu(0);  h_beta = 0: beta = 0 in eq. 14, M1 = P;
//   cohesion_a = 0: c(eta) = 0 in eq. 8;  e2 = nu2 = 0: E = E(1), nu = nu(1) for every eta in eq. 3;
//   cap_n = 0: the eta^n factor of p_c in eq. 23 is 1;
//   copper c3 = 0: exp(-c3 T) = 1 (no thermal softening); c4 = 0: no rate term (Table 5).
// Parameters of a term's form that no value switches off were tried as "companions" fitted with
// it (2026-12-16): b of mu_s(eta) with friction evolution let it absorb a change of s* outside the
// library (2 of 20 seeds then ended "consistent" with the wrong terms), and B of p_c(eta) absorbed
// cap hardening's eta^n (with T_R hidden too the (n, B) refit went to n = 0, B = 147 MPa, chi2
// 1.5e6 against 2.05e6 at the truth, and the pair was lost in 20 of 20 seeds). Not kept.
namespace {

/// A parameter of a term, removed by a zero (every term of the registry is).
EffectParameter parameter(const char* name, double lower, double upper, Scale scale, const char* unit) {
  EffectParameter p;
  p.fit = FitParameter{std::string(name), lower, upper, scale};
  p.off = 0.0;
  p.unit = std::string(unit);
  return p;
}

Effect one(const char* name, const char* law, const char* meaning, const char* param, double lower, double upper,
           Scale scale, const char* unit) {
  return Effect{std::string(name), std::string(law), std::string(meaning),
                {parameter(param, lower, upper, scale, unit)}};
}

/// Another parameter of the term.
Effect and_(Effect e, const char* param, double lower, double upper, Scale scale, const char* unit) {
  e.parameters.push_back(parameter(param, lower, upper, scale, unit));
  return e;
}

}  // namespace

const std::vector<Effect>& effects() {
  static const std::vector<Effect> all = {
      one("rate_dependence", "anand_gu",
          "Duvaut-Lions viscoplasticity: the stress relaxes to the yield surface over the time T_R (eqs. 27-29)",
          "relaxation_time", 1e-11, 1e-7, Scale::log, "s"),
      one("friction_evolution", "anand_gu",
          "the friction coefficient hardens from mu(0) towards mu_s(eta) with plastic shear (eqs. 9-11)", "h_mu", 10.0,
          3000.0, Scale::log, "1"),
      one("dilatancy", "anand_gu",
          "non-associated flow: the layer dilates (mu > mu_cv) or contracts (mu < mu_cv) as it shears (eqs. 12-14)",
          "h_beta", 0.0, 5.0, Scale::linear, "1"),
      one("cohesion", "anand_gu", "a density-dependent cohesion c(eta) adds to the frictional strength (eq. 8)",
          "cohesion_a", 0.0, 100e6, Scale::linear, "Pa"),
      and_(one("density_elasticity", "anand_gu",
               "the Young's modulus and Poisson's ratio vary with the relative density (eq. 3)", "e2", 0.0, 8.0,
               Scale::linear, "1"),
           "nu2", 0.0, 0.8, Scale::linear, "1"),
      one("cap_hardening", "anand_gu",
          "the consolidation pressure p_c(eta) rises faster with density through the factor eta^n (eq. 23)", "cap_n",
          0.0, 10.0, Scale::linear, "1"),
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
