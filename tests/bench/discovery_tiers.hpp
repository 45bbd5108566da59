#pragma once
// The tiers the two discovery statistics programs share (discovery_study on data of `gransph
// synthesize`, discovery_independent on data of the independent hydrostatic reference): each
// candidate hidden alone, changes outside the registry, nothing hidden. They differ in how a
// seed's data are made (a DatasetMaker) and in a few columns and counts of their tables, kept
// as they were by the flags of TableStyle.
#include <omp.h>

#include <algorithm>
#include <cstdio>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "gransph/discovery/workflow.hpp"

namespace gransph::discovery::study {

/// A seed's data: the measurements of the model at `truth` with the noise of `seed`.
using DatasetMaker = std::function<Dataset(const Values& truth, unsigned long seed)>;
/// The hidden value of an effect (its parameters).
using TruthOf = std::function<Values(const std::string& effect)>;

/// What the two programs' tables differ in besides the data.
struct TableStyle {
  /// The singles' table has an "other outcomes" column (discovery_independent).
  bool other_outcomes = false;
  /// A parameter counts as recovered only where the right name alone was added
  /// (discovery_independent); else wherever it was fitted (discovery_study).
  bool parameter_needs_name = false;
  /// The outside table's seeds run in parallel (discovery_independent) or in order.
  bool parallel_outside = false;
};

/// "outcome: added ..." of a report, once in `into` ("; " between).
inline void note_outcome(const Report& r, std::string& into) {
  std::string got = r.outcome + ":";
  for (const auto& x : r.added) got += " " + x;
  if (into.find(got) == std::string::npos) into += (into.empty() ? "" : "; ") + got;
}

/// Each candidate of `pool` hidden alone (`only`: just that one), seeds first .. last: one row each
/// (right name alone, parameter within max(3 sigma, 10%), chi2/dof, excess, look-alike warnings).
inline void singles(const Experiment& e, const Problem& reference, const std::vector<const Effect*>& pool,
                    const Values& off, const DatasetMaker& make, const TruthOf& truth_of, const std::string& only,
                    int first, int last, const TableStyle& style) {
  const int seeds = last - first + 1;
  std::printf(
      "| hidden effect | value | a-priori chance flagged | seeds | right name alone | parameter within max(3 sigma, "
      "10%%) (by the likelihood-ratio set) | chi2/dof in 1 +- 3 sqrt(2/nu) | excess removed >= 80%% | look-alike "
      "warnings |%s mean wall (s) |\n",
      style.other_outcomes ? " other outcomes |" : "");
  std::printf("|---|---|---|---|---|---|---|---|---|%s---|\n", style.other_outcomes ? "---|" : "");
  for (const auto* candidate : pool) {
    const std::string& name = candidate->name;
    const Values value = truth_of(name);
    if (!only.empty() && only != name) continue;
    const std::string param = effect(name).parameters.front().fit.name;
    // What the experiment can see of it before any seed (gransph detectability).
    const Detectability seen = detectability(reference, pool, name, value, 1000);
    int right = 0, param_ok = 0, chi_ok = 0, excess_ok = 0, profiled = 0, look = 0;
    double wall = 0;
    std::string other;
#pragma omp parallel for schedule(dynamic) reduction(+ : right, param_ok, chi_ok, excess_ok, profiled, wall, look)
    for (int s = first; s <= last; ++s) {
      Values truth = off;
      for (const auto& [k, x] : value) truth[k] = x;
      const Problem p(e, make(truth, static_cast<unsigned long>(s)));
      const Report r = discover(p);
      wall += r.wall_time;
      const bool named = r.added.size() == 1 && r.added[0] == name;
      right += named;
      look += r.outcome == kLookAlike;
      const Recovery ok = recovery(r, truth, &p);
      const auto& fitted = r.final.parameters;
      const bool has_param =
          std::any_of(fitted.begin(), fitted.end(), [&](const FitParameter& f) { return f.name == param; });
      const bool fitted_ok = ok.parameters && (style.parameter_needs_name ? named : has_param);
      param_ok += fitted_ok;
      profiled += fitted_ok && ok.by_profile > 0;
      chi_ok += ok.chi2;
      excess_ok += ok.excess;
      if (!named && style.other_outcomes) {
#pragma omp critical
        note_outcome(r, other);
      }
    }
    std::printf("| %s | %s | %.2f (chi2 excess %.0f) | %d | %d | %d (%d) | %d | %d | %d |", name.c_str(),
                describe(value).c_str(), seen.power, seen.lambda, seeds, right, param_ok, profiled, chi_ok, excess_ok,
                look);
    if (style.other_outcomes) std::printf(" %s |", other.empty() ? "-" : other.c_str());
    std::printf(" %.2f |\n", wall / seeds);
    std::fflush(stdout);
  }
}

/// Changes the registry has no term for (a parameter and its hidden value each), seeds
/// 2000 + first .. 2000 + last: how often the answer is unexplained, a look-alike, ambiguous, a
/// (wrong) consistent with a term, or consistent with nothing added (the change not seen).
inline void outside(const Experiment& e, const Values& off, const DatasetMaker& make,
                    const std::vector<std::pair<std::string, double>>& changes, int first, int last,
                    const TableStyle& style) {
  std::printf(
      "\n| hidden change outside the library | seeds | unexplained | look-alike | ambiguous | consistent with a term "
      "(wrong) | consistent, nothing added (not seen) | added (or partial) |\n|---|---|---|---|---|---|---|---|\n");
  for (const auto& [param, value] : changes) {
    int unexplained = 0, nothing = 0, look = 0, ambiguous = 0, plain = 0;
    std::string added;
#pragma omp parallel for schedule(dynamic) reduction(+ : unexplained, nothing, look, ambiguous, plain) if (style.parallel_outside)
    for (int s = first; s <= last; ++s) {
      Values truth = off;
      truth[param] = value;
      const Problem p(e, make(truth, static_cast<unsigned long>(2000 + s)));
      const Report r = discover(p);
      unexplained += r.outcome == kUnexplained;
      look += r.outcome == kLookAlike;
      ambiguous += r.outcome == kAmbiguous;
      plain += r.outcome == kConsistent && !r.added.empty();
      nothing += r.outcome == kConsistent && r.added.empty();
#pragma omp critical
      {
        for (const auto& a : r.added)
          if (added.find(a) == std::string::npos) added += (added.empty() ? "" : ", ") + a;
        for (const auto& a : r.partial)
          if (added.find("(" + a + ")") == std::string::npos) added += (added.empty() ? "" : ", ") + ("(" + a + ")");
      }
    }
    std::printf("| %s = %g | %d | %d | %d | %d | %d | %d | %s |\n", param.c_str(), value, last - first + 1, unexplained,
                look, ambiguous, plain, nothing, added.empty() ? "-" : added.c_str());
    std::fflush(stdout);
  }
}

/// Nothing hidden, seeds 1001 .. 1000 + null_seeds.
struct NullTier {
  int nothing = 0;     ///< nothing added
  int consistent = 0;  ///< nothing added and consistent
  double wall = 0.0;   ///< s, summed
};
inline NullTier null_tier(const Experiment& e, const Values& off, const DatasetMaker& make, int null_seeds) {
  int nothing = 0, consistent = 0;
  double wall = 0;
#pragma omp parallel for schedule(dynamic) reduction(+ : nothing, consistent, wall)
  for (int s = 1; s <= null_seeds; ++s) {
    const Problem p(e, make(off, static_cast<unsigned long>(1000 + s)));
    const Report r = discover(p);
    wall += r.wall_time;
    nothing += r.added.empty();
    consistent += r.added.empty() && r.outcome == kConsistent;
  }
  return {nothing, consistent, wall};
}

}  // namespace gransph::discovery::study
