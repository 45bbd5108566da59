#pragma once
// The tiers the two discovery statistics programs share (discovery_study on data of `gransph
// synthesize`, discovery_independent on data of the independent reference, point_reference.hpp): each
// candidate hidden alone, every two of them together, changes outside the registry, nothing hidden. They differ in how a
// seed's data are made (a DatasetMaker) and in a few columns and counts of their tables, kept
// as they were by the flags of TableStyle.
#include <omp.h>

#include <algorithm>
#include <cstdio>
#include <functional>
#include <random>
#include <stdexcept>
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
  /// The maker may fail where a path leaves what it implements (discovery_independent's reference):
  /// each row first tries to make its data and says "no data: why" if it cannot. (gransph
  /// synthesize always makes them, and in the SPH tier a try costs a whole run.)
  bool data_may_fail = false;
};

/// `base` with the parameters of `value` set to theirs: a row's truth (off and the hidden values).
inline Values overlay(Values base, const Values& value) {
  for (const auto& [k, x] : value) base[k] = x;
  return base;
}

/// "outcome: added ..." of a report, once in `into` ("; " between).
inline void note_outcome(const Report& r, std::string& into) {
  std::string got = r.outcome + ":";
  for (const auto& x : r.added) got += " " + x;
  if (into.find(got) == std::string::npos) into += (into.empty() ? "" : "; ") + got;
}

/// Why no data can be made at off with `value` set (the maker's exception: an independent
/// implementation that does not cover where the path goes there), or "" (also where the style says
/// the maker cannot fail).
inline std::string unmade(const DatasetMaker& make, const Values& off, const Values& value, const TableStyle& style) {
  if (!style.data_may_fail) return "";
  try {
    make(overlay(off, value), 0);
  } catch (const std::exception& x) {
    return x.what();
  }
  return "";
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
    if (const std::string why = unmade(make, off, value, style); !why.empty()) {
      std::printf("| %s | %s | no data: %s |\n", name.c_str(), describe(value).c_str(), why.c_str());
      continue;
    }
    // What the experiment can see of it before any seed (gransph detectability).
    const Detectability seen = detectability(reference, pool, name, value, 1000);
    int right = 0, param_ok = 0, chi_ok = 0, excess_ok = 0, profiled = 0, look = 0;
    double wall = 0;
    std::string other;
#pragma omp parallel for schedule(dynamic) reduction(+ : right, param_ok, chi_ok, excess_ok, profiled, wall, look)
    for (int s = first; s <= last; ++s) {
      const Values truth = overlay(off, value);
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

/// Two effects hidden together (the criterion "both named, no third"), every pair of the candidates
/// of `pool` the experiment can see (a-priori chance flagged >= 0.95 at its hidden value) and whose
/// data alone the maker can make, seeds
/// 3000 + first .. 3000 + last: one row each (both named and no third, both parameters within
/// max(3 sigma, 10%), chi2/dof, excess, the other outcomes).
inline void pairs(const Experiment& e, const Problem& reference, const std::vector<const Effect*>& pool,
                  const Values& off, const DatasetMaker& make, const TruthOf& truth_of, int first, int last,
                  const TableStyle& style) {
  std::vector<std::string> seen_names, unmade_alone;
  for (const auto* c : pool) {
    if (!unmade(make, off, truth_of(c->name), style).empty())
      unmade_alone.push_back(c->name);  // no data alone, so none in a pair
    else if (detectability(reference, pool, c->name, truth_of(c->name), 1000).power >= 0.95)
      seen_names.push_back(c->name);
  }
  if (!unmade_alone.empty()) {
    std::printf("\nno data for these alone, so in no pair:");
    for (const auto& n : unmade_alone) std::printf(" %s", n.c_str());
    std::printf("\n");
  }
  std::printf(
      "\n| hidden pair | seeds | both named, no third | parameters within max(3 sigma, 10%%) (by the "
      "likelihood-ratio set) | chi2/dof in 1 +- 3 sqrt(2/nu) | excess removed >= 80%% | other outcomes |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  for (std::size_t a = 0; a < seen_names.size(); ++a)
    for (std::size_t b = a + 1; b < seen_names.size(); ++b) {
      const std::string& n1 = seen_names[a];
      const std::string& n2 = seen_names[b];
      const Values value = overlay(truth_of(n1), truth_of(n2));
      if (const std::string why = unmade(make, off, value, style); !why.empty()) {
        std::printf("| %s + %s | no data: %s |\n", n1.c_str(), n2.c_str(), why.c_str());
        continue;
      }
      int both = 0, param_ok = 0, chi_ok = 0, excess_ok = 0, profiled = 0;
      std::string other;
#pragma omp parallel for schedule(dynamic) reduction(+ : both, param_ok, chi_ok, excess_ok, profiled)
      for (int s = first; s <= last; ++s) {
        const Values truth = overlay(off, value);
        const Problem p(e, make(truth, static_cast<unsigned long>(3000 + s)));
        const Report r = discover(p);
        const bool named = r.added.size() == 2 && std::count(r.added.begin(), r.added.end(), n1) == 1 &&
                           std::count(r.added.begin(), r.added.end(), n2) == 1;
        both += named;
        const Recovery ok = recovery(r, truth, &p);
        param_ok += named && ok.parameters;
        profiled += named && ok.parameters && ok.by_profile > 0;
        chi_ok += ok.chi2;
        excess_ok += ok.excess;
        if (!named) {
#pragma omp critical
          note_outcome(r, other);
        }
      }
      std::printf("| %s + %s | %d | %d | %d (%d) | %d | %d | %s |\n", n1.c_str(), n2.c_str(), last - first + 1, both,
                  param_ok, profiled, chi_ok, excess_ok, other.empty() ? "-" : other.c_str());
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
    if (const std::string why = unmade(make, off, {{param, value}}, style); !why.empty()) {
      std::printf("| %s = %g | no data: %s |\n", param.c_str(), value, why.c_str());
      continue;
    }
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

/// The whiteness test's false alarms on noise alone: the Ljung-Box p of each final detection, how
/// many failed the family on it alone (Detection::whiteness_only), and of those how many at or above
/// kWhitenessFloor.
struct Whiteness {
  std::vector<double> p;
  int alone = 0, alone_above_floor = 0;
  void add(const Detection& d) {
    p.push_back(d.ljung_box.p_value);
    alone += d.whiteness_only;
    alone_above_floor += d.whiteness_only && d.ljung_box.p_value >= kWhitenessFloor;
  }
  /// One line: how many p below each of 1e-3 ... 1e-10, the smallest, the failures on it alone.
  void print(const char* what) const {
    std::printf("\nLjung-Box p on %s (%zu): below", what, p.size());
    for (const double x : {1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10})
      std::printf(" %g: %td;", x, std::count_if(p.begin(), p.end(), [&](double q) { return q < x; }));
    std::printf(" smallest %.3g; the family failing on it alone %d, at or above the floor %g %d\n",
                p.empty() ? 1.0 : *std::min_element(p.begin(), p.end()), alone, kWhitenessFloor, alone_above_floor);
  }
};

/// Nothing hidden, seeds 1001 .. 1000 + null_seeds.
struct NullTier {
  int nothing = 0;      ///< nothing added
  int consistent = 0;   ///< nothing added and consistent
  double wall = 0.0;    ///< s, summed
  Whiteness whiteness;  ///< of the final detections, in seed order
};
inline NullTier null_tier(const Experiment& e, const Values& off, const DatasetMaker& make, int null_seeds) {
  int nothing = 0, consistent = 0;
  double wall = 0;
  std::vector<Detection> last(static_cast<std::size_t>(std::max(null_seeds, 0)));
#pragma omp parallel for schedule(dynamic) reduction(+ : nothing, consistent, wall)
  for (int s = 1; s <= null_seeds; ++s) {
    const Problem p(e, make(off, static_cast<unsigned long>(1000 + s)));
    const Report r = discover(p);
    wall += r.wall_time;
    nothing += r.added.empty();
    consistent += r.added.empty() && r.outcome == kConsistent;
    last[static_cast<std::size_t>(s - 1)] = r.final_detection;
  }
  NullTier n{nothing, consistent, wall, {}};
  for (const auto& d : last) n.whiteness.add(d);
  return n;
}

/// The null tier's residuals without its model runs, for the whiteness test's far tail: `draws`
/// vectors of the experiment's whitened noise (standard normals; with no baseline parameters the
/// null fit leaves the noise as it is), each through detect().
inline Whiteness whiteness_draws(const Problem& reference, long draws) {
  if (!reference.experiment().baseline.empty())
    throw std::invalid_argument(
        "whiteness draws: the experiment fits baseline parameters, which change the null "
        "residuals; run its null tier instead");
  Whiteness out;
  Fitted f;
  f.w.resize(static_cast<Eigen::Index>(reference.points()));
  std::mt19937_64 rng(1);
  std::normal_distribution<double> z(0.0, 1.0);
  for (long k = 0; k < draws; ++k) {
    for (Eigen::Index i = 0; i < f.w.size(); ++i) f.w[i] = z(rng);
    f.chi2 = f.w.squaredNorm();
    out.add(detect(reference, f, reference.experiment().significance));
  }
  return out;
}

}  // namespace gransph::discovery::study
