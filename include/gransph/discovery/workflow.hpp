#pragma once
// `gransph discover`: find where simulation and measurement disagree, name the missing effect,
// add it, and show the gap shrink. cases/README.md "Discrepancy workflow" states every test,
// threshold and formula used here.
#include <cmath>
#include <cstdio>
#include <optional>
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
  int ljung_box_lags = 0;      ///< Ljung-Box over lags 1 .. this
  std::vector<WindowMisfit> windows;
  bool consistent = true;  ///< no test of the family (windows, chi2, runs, Ljung-Box; Holm) below the significance
  /// Not consistent, and on Ljung-Box alone: the windows, the global chi2 and the runs test, Holm-corrected
  /// among themselves, all pass the significance (the whiteness rule, kWhitenessFloor).
  bool whiteness_only = false;
  double chi2_per_dof() const { return dof > 0 ? chi2 / dof : 0.0; }
};

/// Detect: the tests on the whitened residuals of a fit with `n_free` fitted parameters.
Detection detect(const Problem& p, const Fitted& f, double significance);

/// The whiteness rule's floor (cases/README.md "Discrepancy workflow", Outcomes). A loop that would
/// stop unexplained after adding terms ends consistent instead when its misfit fails the family on
/// the Ljung-Box test alone (Detection::whiteness_only) with Ljung-Box's p at or above this floor, no
/// candidate passes the likelihood-ratio test and BIC on it, and every added term's likelihood-ratio
/// p lies below the floor. The floor is the largest power of ten below which white noise falls in
/// fewer than 1e-5 of draws (a thousandth of the family's size 0.01) in every shipped point
/// experiment: measured with `discovery_study EXP 0 1000000 whiteness`, 1 to 5 of 1e6 draws below
/// 1e-9 (4 to 11 below 1e-8, 11 in the monotonic experiment's 100 points). The chi^2 tail understates
/// noise's rate there: p < 1e-6 in 40 of 1e6 draws of the point experiment's 300 points, not 1.
inline constexpr double kWhitenessFloor = 1e-9;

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
  /// The term's main (first) parameter at an end of its search range that is not its off value:
  /// the rise of its profile over the last tenth of the range. Flat (rise < 1): the data cannot
  /// bound it on that side, and the term is judged as any other (bounded on one side only).
  /// Not flat: the data want it beyond the range; the term is refused on that technicality
  /// (beyond_range), but its chi2 still counts against rivals that fit far worse.
  bool main_at_bound = false, bound_flat = false, beyond_range = false;
  double bound_rise = 0.0;
  /// Passes the likelihood-ratio test, BIC and the half-the-excess rule (accepted or not).
  bool passes_tests = false;
};

/// A fitted parameter of an added term measured against its prior (the law's parameter table:
/// its plausible range and calibrated value, `gransph laws`).
struct CalibrationDistance {
  std::string effect, parameter, unit;
  double value = 0.0, sigma = 0.0;
  std::optional<double> calibrated;  ///< none where the table states no calibration
  double plausible_lower = -HUGE_VAL, plausible_upper = HUGE_VAL;
  double sigmas = 0.0;  ///< distance from the calibration in sigma (see calibration_distances)
  double ratio = 1.0;   ///< value / calibrated
  /// The value lies outside the plausible range by more than 3 sigma; or more than a factor
  /// kLookAlikeFactor from the calibration and more than 3 sigma from it.
  bool outside_plausible = false, far_from_calibration = false;
  bool look_alike() const { return outside_plausible || far_from_calibration; }
};
/// The factor from a calibrated value beyond which a fitted value is a look-alike's.
inline constexpr double kLookAlikeFactor = 5.0;
/// The distances of the parameters of effect `e` in fit `f` (the law `law`'s table). With the
/// problem, "3 sigma" is the likelihood-ratio set at delta chi2 = 9 (a refit with the parameter
/// held at the plausible end or the calibration, where the test needs it) and `sigmas` the
/// signed sqrt of chi2's rise at the calibration; without, the Jacobian's sigma.
std::vector<CalibrationDistance> calibration_distances(const Effect& e, const Fitted& f, const std::string& law,
                                                       const Problem* p = nullptr);
/// One line per look-alike parameter: "explained by E, but only with e2 = 0.5 (1) against the
/// calibrated 3.66 (ratio 0.14, 420 sigma), outside its plausible range [1, 8]"; empty when none.
std::string look_alike_text(const std::vector<CalibrationDistance>& d);

struct Iteration {
  Fitted before;
  Detection detection;
  std::vector<Score> scores;                      ///< sorted, best first
  std::vector<std::vector<double>> collinearity;  ///< |cos| between the scores' directions
  std::vector<Decision> tried;                    ///< the best (and its rivals when close)
  std::string added;                              ///< "" when none
  std::string outcome;                            ///< why the loop went on or stopped
};

/// The outcomes, best first (cases/README.md "Discrepancy workflow", Outcomes): each is what one
/// rule yields, and none can hold with another. Invalid data never reach a report: the reader
/// or detect() refuses them (exit 2, naming the file, line and column).
inline constexpr const char* kConsistent = "consistent";  ///< the misfit is noise, every added term plausible
inline constexpr const char* kLookAlike = "look-alike";  ///< consistent, but an added term only with implausible values
inline constexpr const char* kAmbiguous = "ambiguous";   ///< two candidates explain it alike: nothing added for it
inline constexpr const char* kUnexplained = "unexplained";  ///< a misfit left that no candidate explains: nothing added

struct Report {
  std::vector<Iteration> iterations;
  Fitted initial, final;
  Detection final_detection;
  /// The terms the outcome stands on: empty unless it is consistent or look-alike (or ambiguous
  /// after earlier terms were added and the misfit they left was split alike).
  std::vector<std::string> added;
  std::string outcome;  ///< kConsistent, kLookAlike, kAmbiguous or kUnexplained
  std::string stop;     ///< why the loop stopped, one line
  /// Unexplained: the terms the loop had added on the way (each removed part of the misfit, the
  /// rest is not noise); `final` is the fit with them, `added` is empty.
  std::vector<std::string> partial;
  std::vector<CalibrationDistance> calibration;  ///< every parameter of every term added (or partial)
  std::string look_alike;                        ///< look_alike_text of `calibration`, "" when none
  /// Consistent by the whiteness rule (kWhitenessFloor): which test failed, its p, and why the
  /// outcome stands; "" otherwise.
  std::string whiteness;
  /// Bounded on one side only: a main parameter at an end of its range on a flat profile, with its
  /// one-sided interval at delta chi2 = 1 (e.g. "h_beta >= 1.9 (1); the data cannot bound it above").
  std::vector<std::string> one_sided;
  std::vector<std::string> ambiguous;  ///< the pair
  std::string separating_loading;      ///< the loading that would separate them (or test the look-alike)
  double separation = 0.0;             ///< their largest difference on it, in units of the data's sigma
  std::string separation_between;      ///< what the separation compares, one line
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

/// Above which value an experiment cannot measure an effect's main parameter: the term at z of
/// its range (every parameter together, as a score probe) against it at the range's upper end,
/// for z = 0.1, 0.2, ..., 0.9. lambda(z) = |P (w(z) - w(1))|^2, P off the baseline fit's
/// sensitivities, is the expected chi2 by which data made at one would reject the other. The
/// path cannot measure the parameter above `above` when lambda < 1 for every z from there up (the
/// profile of such data is flat within 1 to the range's end); NaN: it can everywhere.
struct Resolution {
  std::string effect, parameter;
  double above = std::nan("");
  std::vector<std::pair<double, double>> lambda;  ///< (value, lambda) per z
  double top_vs_off = HUGE_VAL;                   ///< lambda of the range's end against the term off
};
Resolution resolution(const Problem& p, const std::vector<const Effect*>& pool, const std::string& effect);

}  // namespace gransph::discovery
