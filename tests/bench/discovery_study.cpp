// The discrepancy workflow's statistics at the material point (issue 6, section 5): for each
// candidate effect hidden alone in synthetic data, over seeds, how often the right name and
// nothing else is added, the parameter recovered within max(3 sigma, 10%), the final chi2/dof
// within 1 +- 3 sqrt(2/nu) and at least 80% of the excess misfit removed; and for data with
// nothing hidden, how often nothing is added; for changes outside the registry, how often the
// answer is "unexplained". Prints one row per effect (tools/discovery_study).
//   discovery_study SOURCE_DIR [SEEDS] [NULL_SEEDS] [EFFECT|outside|null]
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "gransph/discovery/workflow.hpp"

using namespace gransph::discovery;

namespace {

/// The hidden values: each effect at a typical value of the paper's Table 3.
const std::vector<std::pair<std::string, double>> kTruth = {
    {"rate_dependence", 1e-10}, {"friction_evolution", 300.0}, {"dilatancy", 1.0},
    {"cohesion", 30e6},        {"density_elasticity", 3.6619}, {"cap_hardening", 5.0}};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: discovery_study SOURCE_DIR [SEEDS] [NULL_SEEDS] [EFFECT]\n");
    return 2;
  }
  const std::string exp = std::string(argv[1]) + "/cases/discovery/al2o3_point_experiment.toml";
  const int seeds = argc > 2 ? std::stoi(argv[2]) : 20, null_seeds = argc > 3 ? std::stoi(argv[3]) : 100;
  const std::string only = argc > 4 ? argv[4] : "";
  Values off;
  for (const auto& e : effects())
    if (e.law == "anand_gu") off[e.parameters.front().fit.name] = e.parameters.front().off;
  std::printf("| hidden effect | value | seeds | right name alone | parameter within max(3 sigma, 10%%) | chi2/dof in 1 +- 3 sqrt(2/nu) | excess removed >= 80%% | mean wall (s) |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  for (const auto& [name, value] : kTruth) {
    if (!only.empty() && only != name) continue;
    const std::string param = effect(name).parameters.front().fit.name;
    int right = 0, param_ok = 0, chi_ok = 0, excess_ok = 0;
    double wall = 0;
#pragma omp parallel for schedule(dynamic) reduction(+ : right, param_ok, chi_ok, excess_ok, wall)
    for (int s = 1; s <= seeds; ++s) {
      const Problem p0 = load_problem(exp);
      Values truth = off;
      truth[param] = value;
      const Problem p(p0.experiment(), synthesize(p0, truth, static_cast<unsigned long>(s)));
      const Report r = discover(p);
      wall += r.wall_time;
      right += r.added.size() == 1 && r.added[0] == name;
      for (std::size_t k = 0; k < r.final.parameters.size(); ++k)
        if (r.final.parameters[k].name == param)
          param_ok += std::abs(r.final.values[k] - value) <= std::max(3 * r.final.sigma[k], 0.1 * value);
      const double nu = r.final_detection.dof;
      chi_ok += std::abs(r.final_detection.chi2_per_dof() - 1.0) < 3 * std::sqrt(2.0 / nu);
      const double e0 = r.initial.chi2 - nu, e1 = r.final.chi2 - nu;
      excess_ok += e0 > 0 && e1 <= 0.2 * e0;
    }
    std::printf("| %s | %s = %g | %d | %d | %d | %d | %d | %.2f |\n", name.c_str(), param.c_str(), value, seeds, right,
                param_ok, chi_ok, excess_ok, wall / seeds);
    std::fflush(stdout);
  }
  if (only.empty() || only == "outside") {
    // Changes the registry has no term for: the answer must be "unexplained".
    const std::vector<std::pair<std::string, double>> outside = {
        {"s_star", 300e6}, {"cap_shape", 0.9}, {"mu0", 0.7}, {"eta_m", 0.35}};
    std::printf("\n| hidden change outside the library | seeds | unexplained | nothing added | added |\n|---|---|---|---|---|\n");
    for (const auto& [param, value] : outside) {
      int unexplained = 0, nothing = 0;
      std::string added;
      for (int s = 1; s <= seeds; ++s) {
        const Problem p0 = load_problem(exp);
        Values truth = off;
        truth[param] = value;
        const Problem p(p0.experiment(), synthesize(p0, truth, static_cast<unsigned long>(2000 + s)));
        const Report r = discover(p);
        unexplained += r.outcome == "unexplained";
        nothing += r.added.empty();
        for (const auto& a : r.added)
          if (added.find(a) == std::string::npos) added += (added.empty() ? "" : ", ") + a;
      }
      std::printf("| %s = %g | %d | %d | %d | %s |\n", param.c_str(), value, seeds, unexplained, nothing,
                  added.empty() ? "-" : added.c_str());
      std::fflush(stdout);
    }
  }
  if (only.empty() || only == "null") {
    int nothing = 0;
    double wall = 0;
#pragma omp parallel for schedule(dynamic) reduction(+ : nothing, wall)
    for (int s = 1; s <= null_seeds; ++s) {
      const Problem p0 = load_problem(exp);
      const Problem p(p0.experiment(), synthesize(p0, off, static_cast<unsigned long>(1000 + s)));
      const Report r = discover(p);
      wall += r.wall_time;
      nothing += r.added.empty();
    }
    std::printf("\nnull (nothing hidden): nothing added in %d of %d seeds (mean %.2f s)\n", nothing, null_seeds,
                wall / null_seeds);
  }
  return 0;
}
