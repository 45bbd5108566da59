// The discrepancy workflow's statistics (its recovery criteria, cases/README.md "Discrepancy workflow")
// on one experiment: for each of its candidate effects hidden alone in synthetic data, over
// seeds, how often the right name and nothing else is added, the parameter recovered within
// max(3 sigma, 10%), the final chi2/dof within 1 +- 3 sqrt(2/nu) and at least 80% of the excess
// misfit removed; and for data with nothing hidden, how often nothing is added; for changes
// outside the registry, how often the answer is "unexplained"; for two effects hidden together,
// how often both and nothing else are added. Prints one row per effect or pair (tools/discovery_study).
//   discovery_study EXPERIMENT [SEEDS] [NULL_SEEDS] [EFFECT|pairs|outside|null|whiteness] [FIRST_SEED]
// ("whiteness": NULL_SEEDS draws of the null tier's residuals, without model runs, through the
// tests: the Ljung-Box false alarms of noise alone, for the whiteness floor).
// (seeds FIRST_SEED .. FIRST_SEED + SEEDS - 1, default 1: a later run adds seeds to an earlier one's).
// "3 sigma" of a parameter is also its likelihood-ratio set at delta chi2 = 9 where the
// Jacobian's sigma miss the truth (discovery::recovery); the count in brackets is of those.
// Seeds run in parallel (one model run per thread). The singles, pairs, outside and null tiers are
// discovery_tiers.hpp's, shared with discovery_independent; the data here are gransph synthesize's.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "discovery_tiers.hpp"
#include "gransph/discovery/workflow.hpp"

using namespace gransph::discovery;

namespace {

/// The hidden values: each effect at a typical value of the paper's Table 3 (rate dependence:
/// a T_R whose overstress shows at the experiment's strain rates; cohesion: 30 MPa at the point,
/// 50 MPa in the plate impact, where the text's c(1) = 10 MPa is flagged in only 24% of noise
/// draws (`gransph detectability`) and 50 MPa in all).
/// The effect's parameters at their hidden values.
Values truth_values(const std::string& effect, Tier tier) {
  if (effect == "rate_dependence") return {{"relaxation_time", tier == Tier::sph ? 3e-10 : 1e-10}};
  if (effect == "friction_evolution") return {{"h_mu", 300.0}};
  if (effect == "dilatancy") return {{"h_beta", 1.0}};
  if (effect == "cohesion") return {{"cohesion_a", tier == Tier::sph ? 50e6 : 30e6}};
  if (effect == "density_elasticity") return {{"e2", 3.6619}, {"nu2", 0.18149}};  // Table 3
  if (effect == "cap_hardening") return {{"cap_n", 5.0}};
  if (effect == "thermal_softening") return {{"c3", 2.8e-3}};
  if (effect == "rate_sensitivity") return {{"c4", 1.15e-4}};
  return {};
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(
        stderr,
        "usage: discovery_study EXPERIMENT [SEEDS] [NULL_SEEDS] [EFFECT|pairs|outside|null|whiteness] [FIRST_SEED]\n");
    return 2;
  }
  const std::string exp = argv[1];
  const int seeds = argc > 2 ? std::stoi(argv[2]) : 20, null_seeds = argc > 3 ? std::stoi(argv[3]) : 100;
  const std::string only = argc > 4 ? argv[4] : "";
  const int first = argc > 5 ? std::stoi(argv[5]) : 1, last = first + seeds - 1;
  // The experiment's candidates (default: every effect of its law), all off: the analysis's start.
  const Problem reference = load_problem(exp);
  const Tier tier = reference.experiment().tier;
  const auto pool = candidate_pool(reference);
  const Values off = off_values(pool);
  // A seed's data: gransph synthesize on the experiment's own model (a Problem per seed: seeds run
  // on threads).
  const study::DatasetMaker make = [&](const Values& truth, unsigned long seed) {
    return synthesize(load_problem(exp), truth, seed);
  };
  const Experiment& e = reference.experiment();
  study::singles(
      e, reference, pool, off, make, [&](const std::string& n) { return truth_values(n, tier); }, only, first, last,
      study::TableStyle{});
  if (only == "pairs" || (only.empty() && tier == Tier::point))
    study::pairs(
        e, reference, pool, off, make, [&](const std::string& n) { return truth_values(n, tier); }, first, last,
        study::TableStyle{});
  if (only == "outside" || (only.empty() && reference.law() == "anand_gu" && tier == Tier::point)) {
    // Changes the registry has no term for: the answer must be "unexplained". Seeds in order.
    study::outside(e, off, make, {{"s_star", 300e6}, {"cap_shape", 0.9}, {"mu0", 0.7}, {"eta_m", 0.35}}, first, last,
                   study::TableStyle{});
  }
  if (only.empty() || only == "null") {
    const study::NullTier n = study::null_tier(e, off, make, null_seeds);
    std::printf(
        "\nnull (nothing hidden): nothing added in %d of %d seeds, of them %d consistent (the rest unexplained: "
        "noise the test family flags) (mean %.2f s)\n",
        n.nothing, null_seeds, n.consistent, n.wall / null_seeds);
    n.whiteness.print("the null tier's final detections");
  }
  // The whiteness test's far tail: NULL_SEEDS draws of the null tier's residuals without model runs.
  if (only == "whiteness") study::whiteness_draws(reference, null_seeds).print("draws of the experiment's noise");
  return 0;
}
