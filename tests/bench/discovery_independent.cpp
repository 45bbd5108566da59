// The discrepancy workflow on data it did not make: the independent experiments'
// (cases/discovery/al2o3_hydrostatic*_experiment.toml, al2o3_sheared_experiment.toml)
// measurements come from the independent implementation of the Anand-Gu law in
// tests/unit/discovery/point_reference.hpp (reference_measurements.hpp: Gaussian noise of 1% of
// each channel's range); gransph discover then analyses them with the law's own code.
//   discovery_independent EXPERIMENT write NAME=VALUE ... [seed=N]
//       write the experiment's data file: every candidate off but the values given (seed 1)
//   discovery_independent EXPERIMENT study [SEEDS=20] [NULL_SEEDS=100] [FIRST_SEED=1]
//       the statistics of tools/discovery_study on such data: each candidate hidden alone, changes
//       outside the registry, nothing hidden (tools/discovery_study hydrostatic|sheared ...); a
//       row whose data the reference cannot make (its path leaves what the reference implements,
//       e.g. the cap and the cone together) says so instead
//   discovery_independent EXPERIMENT pairs [SEEDS=20] [FIRST_SEED=1]
//       every two of the candidates the experiment can see hidden together (tools/discovery_study
//       hydrostatic|... pairs)
// Seeds run in parallel (OMP_NUM_THREADS). The tiers are discovery_tiers.hpp's, shared with
// discovery_study: the data (reference::measure) and the tables' TableStyle differ.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "../unit/discovery/reference_measurements.hpp"
#include "discovery_tiers.hpp"
#include "gransph/discovery/workflow.hpp"

using namespace gransph::discovery;
using gransph::discovery::reference::measure;

namespace {

Values parse(int argc, char** argv, int from, unsigned long& seed) {
  Values v;
  for (int i = from; i < argc; ++i) {
    const std::string a = argv[i];
    const auto eq = a.find('=');
    if (eq == std::string::npos) throw std::invalid_argument("expected NAME=VALUE, got " + a);
    if (a.substr(0, eq) == "seed")
      seed = std::stoul(a.substr(eq + 1));
    else
      v[a.substr(0, eq)] = std::stod(a.substr(eq + 1));
  }
  return v;
}

/// The hidden values of the study: Table 3 where it gives one; T_R a relaxation time whose
/// overstress shows at 3e5 /s of volume strain rate (about 60 MPa with the dense modulus).
Values truth_values(const std::string& effect) {
  if (effect == "rate_dependence") return {{"relaxation_time", 1e-9}};
  if (effect == "friction_evolution") return {{"h_mu", 300.0}};
  if (effect == "dilatancy") return {{"h_beta", 2.5}};
  if (effect == "cohesion") return {{"cohesion_a", 30e6}};
  if (effect == "density_elasticity") return {{"e2", 3.6619}, {"nu2", 0.18149}};
  if (effect == "cap_hardening") return {{"cap_n", 5.0}};
  return {};
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr,
                 "usage: discovery_independent EXPERIMENT write NAME=VALUE ... [seed=N]\n"
                 "       discovery_independent EXPERIMENT study [SEEDS] [NULL_SEEDS] [FIRST_SEED]\n"
                 "       discovery_independent EXPERIMENT pairs [SEEDS] [FIRST_SEED]\n");
    return 2;
  }
  const std::string exp = argv[1], what = argv[2];
  const Experiment e = read_experiment(exp);
  if (what == "write") {
    // Every Anand-Gu candidate off (the data file may not exist yet: no Problem is built).
    unsigned long seed = 1;
    const Values given = parse(argc, argv, 3, seed);
    Values truth;
    for (const auto& x : effects())
      if (x.law == "anand_gu")
        for (const auto& q : x.parameters) truth[q.fit.name] = q.off;
    for (const auto& [k, v] : given) truth[k] = v;
    write_measurements(e.data_path, measure(e, truth, seed));
    std::printf("wrote %s (%s, seed %lu)\n", e.data_path.c_str(), describe(truth).c_str(), seed);
    return 0;
  }
  if (what != "study" && what != "pairs") {
    std::fprintf(stderr, "discovery_independent: expected write, study or pairs, got '%s'\n", what.c_str());
    return 2;
  }
  const bool pairs = what == "pairs";
  const int seeds = argc > 3 ? std::stoi(argv[3]) : 20;
  const int null_seeds = !pairs && argc > 4 ? std::stoi(argv[4]) : 100;
  const int first_arg = pairs ? 4 : 5;
  const int first = argc > first_arg ? std::stoi(argv[first_arg]) : 1, last = first + seeds - 1;
  const Problem reference = load_problem(exp);
  const auto pool = candidate_pool(reference);
  const Values off = off_values(pool);
  // The reference against the law's code on noise-free data of the off model: chi2 per point.
  {
    const Problem p(e, measure(e, off, 0));
    std::printf("reference against the law's code (every candidate off, no noise): chi2 %.3g over %zu points\n\n",
                p.whitened(off).squaredNorm(), p.points());
  }
  // A seed's data: the independent reference's measurements.
  const study::DatasetMaker make = [&](const Values& truth, unsigned long seed) { return measure(e, truth, seed); };
  const study::TableStyle style{
      .other_outcomes = true, .parameter_needs_name = true, .parallel_outside = true, .data_may_fail = true};
  if (pairs) {
    study::pairs(e, reference, pool, off, make, truth_values, first, last, style);
    return 0;
  }
  study::singles(e, reference, pool, off, make, truth_values, "", first, last, style);
  // Changes the registry has no term for: the answer must not be a plain "consistent".
  study::outside(e, off, make,
                 {{"eta_m", 0.35},
                  {"cap_b", 300e6},
                  {"dense_youngs_modulus", 250e9},
                  {"bulk_pressure_coefficient", -1e-9},
                  {"bulk_pressure_coefficient", 1e-8},
                  {"shear_pressure_coefficient", -1e-9},
                  {"shear_pressure_coefficient", -2e-9}},
                 first, last, style);
  const study::NullTier n = study::null_tier(e, off, make, null_seeds);
  std::printf("\nnull (nothing hidden): consistent with nothing added in %d of %d seeds (mean %.2f s)\n", n.consistent,
              null_seeds, n.wall / std::max(null_seeds, 1));
  n.whiteness.print("the null tier's final detections");
  return 0;
}
