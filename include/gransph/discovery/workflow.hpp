#pragma once
// `gransph discover`: find where simulation and measurement disagree, name the missing effect,
// add it, and show the gap shrink. cases/README.md "Discrepancy workflow" states every test,
// threshold and formula used here.
#include <cstdio>
#include <string>
#include <vector>

#include "gransph/discovery/effects.hpp"
#include "gransph/discovery/fit.hpp"
#include "gransph/discovery/statistics.hpp"

namespace gransph::discovery {

/// The misfit in one window of the data.
struct WindowMisfit {
  std::string window, phase, channel;  ///< channel "" : all channels
  std::size_t points = 0;
  double chi2 = 0.0, dof = 0.0, p_value = 1.0, p_holm = 1.0;
  double mean_residual = 0.0, max_residual = 0.0;  ///< whitened (y - model), units of the data's sigma
  bool flagged = false;                            ///< p_holm < significance
};

struct Detection {
  double chi2 = 0.0, dof = 0.0, p_value = 1.0;
  TestResult runs, ljung_box;  ///< over all whitened residuals, channel by channel concatenated
  std::vector<WindowMisfit> windows;
  bool consistent = true;  ///< no test of the family (windows, chi2, runs, Ljung-Box; Holm) below the significance
  double chi2_per_dof() const { return dof > 0 ? chi2 / dof : 0.0; }
};

/// Detect: the tests on the whitened residuals of a fit with `n_free` fitted parameters.
Detection detect(const Problem& p, const Fitted& f, double significance);

/// The score (Lagrange-multiplier) test of an inactive candidate at the current fit.
struct Score {
  std::string effect;
  double lm = 0.0;         ///< (d' P w)^2 / (d' P d), one-sided (0 if the effect moves away from the data)
  double p_value = 1.0;    ///< chi^2_1 tail, Bonferroni over the probes
  double probe = 0.0;      ///< the (first) parameter's value whose sensitivity gave lm
  Values refit_start;      ///< the probe with the lowest chi2 (every parameter of the effect): where the refit starts
  double explained = 0.0;  ///< lm / (chi^2 - dof): share of the excess misfit it explains (<= 1)
  Eigen::VectorXd direction;  ///< P d normalised (for collinearity)
};

struct Decision {
  std::string effect;             ///< tried
  Fitted fit;                     ///< with the effect
  double lrt = 0.0, lrt_p = 1.0;  ///< chi^2 before - after; p with the null on a bound
  double delta_bic = 0.0;         ///< lrt - k ln n (> 0 favours the effect)
  double explained = 0.0;         ///< lrt / (chi2_before - dof): the share of the excess removed
  bool accepted = false;
  std::vector<std::string> flags;  ///< compensation
};

struct Iteration {
  Fitted before;
  Detection detection;
  std::vector<Score> scores;                      ///< sorted, best first
  std::vector<std::vector<double>> collinearity;  ///< |cos| between the scores' directions
  std::vector<Decision> tried;                    ///< the best (and its rivals when close)
  std::string added;                              ///< "" when none
  std::string outcome;                            ///< why the loop went on or stopped
};

struct Report {
  std::vector<Iteration> iterations;
  Fitted initial, final;
  Detection final_detection;
  std::vector<std::string> added;
  /// "consistent": the misfit is noise; "unexplained": a misfit no candidate explains;
  /// "ambiguous": two candidates explain it equally; "budget": evaluations spent;
  /// "iterations": max_iterations effects added.
  std::string outcome;
  std::vector<std::string> ambiguous;  ///< the pair
  std::string separating_loading;      ///< the loading that would separate them
  double separation = 0.0;             ///< their largest difference on it, in units of the data's sigma
  long evaluations = 0;
  double wall_time = 0.0;  ///< s
};

/// The candidates of an analysis: `candidates`, else the experiment's, else every effect of the
/// case's law; each checked to belong to that law.
std::vector<const Effect*> candidate_pool(const Problem& p, std::vector<std::string> candidates = {});
/// Their parameters at the off values: the model an analysis starts from (and synthetic data's
/// baseline before an effect is hidden in it).
Values off_values(const std::vector<const Effect*>& pool);

/// The loop (cases/README.md): fit the baseline, detect, score the candidates, add the best if the
/// likelihood-ratio test and BIC both favour it, until the misfit is noise, nothing passes, or
/// the budget is spent. A line per step goes to `log` when one is given.
Report discover(const Problem& p, std::vector<std::string> candidates = {}, std::FILE* log = nullptr);

/// How well a report on synthetic data recovered the truth it was made with (the recovery criteria):
/// every fitted parameter `truth` names within max(3 sigma, 10%) of its true value, the final chi2/dof within
/// 1 +- 3 sqrt(2/nu), and at least 80% of the starting excess misfit (chi2 - nu) removed.
/// Given the problem, "3 sigma" of a parameter that misses the Jacobian's is also its
/// likelihood-ratio set at delta chi2 = 9: the truth is in it when chi2 with the parameter held
/// at the truth and the others refit is within 9 of the minimum (profile_chi2(), one refit). The
/// Jacobian's sigma understate a ridge (cohesion with cap hardening at the point: chi2 within 1
/// of its minimum for A from 26 to 30 MPa, while the Jacobian gave sigma 0.3 MPa).
struct Recovery {
  bool parameters = true, chi2 = false, excess = false;
  int by_profile = 0;  ///< parameters within their likelihood-ratio set only
  bool all() const { return parameters && chi2 && excess; }
};
Recovery recovery(const Report& r, const Values& truth, const Problem* p = nullptr);

/// The effect's parameters at z of their ranges (unit scale), all together: a score probe.
Values at_probe(const Effect& e, double z);

/// What an experiment can see of an effect before any data are taken: the chance that the
/// analysis's first step (detect() on the baseline fit) calls the misfit inconsistent with noise
/// when the effect's parameter is at `value` (the pool's other candidates off) and the data carry
/// the experiment's noise. The noise-free change of the whitened residuals (model at the value
/// minus the model with every candidate off), taken off the baseline fit's sensitivities, plus
/// `draws` standard normal vectors, each through detect(). Two model runs, no fit of the effect.
struct Detectability {
  std::string effect;
  Values at;
  double lambda = 0.0;  ///< |P delta|^2: the expected chi2 excess (noncentrality) it adds
  double power = 0.0;   ///< share of the draws detect() flags
};
/// `at`: the effect's parameters' values (a missing one stays off).
Detectability detectability(const Problem& p, const std::vector<const Effect*>& pool, const std::string& effect,
                            const Values& at, int draws = 1000, unsigned long seed = 1);

}  // namespace gransph::discovery
