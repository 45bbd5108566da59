#pragma once
// Weighted least squares over bounded law parameters: chi^2 = |w|^2 of the whitened
// residuals, minimised by NLopt (BOBYQA, derivative free, bounded) from several starts on the
// unit cube of the parameters' scales, then polished by Gauss-Newton steps; the covariance is
// (J^T J)^-1 with J the whitened Jacobian.
#include <Eigen/Dense>
#include <functional>
#include <string>
#include <vector>

#include "gransph/discovery/problem.hpp"

namespace gransph::discovery {

/// The parameter's value at position z in [0, 1] of its range, and back.
double from_unit(const FitParameter& p, double z);
/// 1 / |column| of J (0 for a zero column): J D has unit columns, the same column space.
Eigen::VectorXd inverse_column_norms(const Eigen::MatrixXd& J);
double to_unit(const FitParameter& p, double x);

struct Fitted {
  std::vector<FitParameter> parameters;
  std::vector<double> values;  ///< at the minimum
  std::vector<double> sigma;   ///< standard deviations (covariance diagonal), same units
  Eigen::MatrixXd covariance, correlation;
  double chi2 = 0.0;
  Eigen::VectorXd w;           ///< whitened residuals at the minimum
  Eigen::MatrixXd J;           ///< d w / d theta (natural units), points x parameters
  std::vector<bool> at_bound;  ///< within 1e-3 of the range's ends (unit scale)
  long evaluations = 0;
  Values all;  ///< every value the model ran with (fixed ones included)
};

/// Fit `free` (starting at `start`, values in natural units) with `fixed` held; `starts` starts:
/// `start`, then points of a Halton sequence. With no free parameter: the model at `fixed`.
Fitted fit(const Problem& p, const std::vector<FitParameter>& free, const std::vector<double>& start,
           const Values& fixed, int starts);

/// A profile-likelihood interval of one fitted parameter: where chi2, minimised over the other
/// free parameters, has risen by `delta` above the fit's minimum.
struct ProfileInterval {
  double lower = 0.0, upper = 0.0;              ///< natural units
  bool lower_open = false, upper_open = false;  ///< the rise is not reached within the range: that end is the range's
  long evaluations = 0;
  bool contains(double x) const { return x >= lower && x <= upper; }
};
/// chi2 with free parameter `k` of `f` held at `value` and the others refit (one start, from
/// their values in `f`): the profile of chi2 at `value`. The likelihood-ratio confidence set at
/// delta is {value : profile_chi2 <= f.chi2 + delta}; one refit decides whether a value is in it.
double profile_chi2(const Problem& p, const Fitted& f, std::size_t k, double value);
/// The interval of free parameter `k` of `f` (delta = 1: one sigma of one parameter; 9: three):
/// the connected part of that set around the minimum.
/// Where the Jacobian's sigma understate a ridge (a curved valley of chi2, or a flat one), this is
/// the honest interval. Each point of the profile is a refit of the others (one start, from the
/// last point's values); each side walks out from the minimum in steps doubling from the
/// Jacobian's sigma, then bisects the crossing to 1/1000 of the first step.
ProfileInterval profile(const Problem& p, const Fitted& f, std::size_t k, double delta);

/// The walk of profile() on any profile: chi2_at(z) on the unit scale of a parameter's range,
/// from its minimum z0 out to where chi2_at reaches `target` (the minimum plus delta) on each
/// side, in steps doubling from `first`, the crossing bisected to 1/1000 of `first`. A side whose
/// rise is not reached within [0, 1] is open: its end is the range's, and the interval is
/// one-sided there ("h_beta >= 1.9; the data cannot bound it above"). Unit-tested on synthetic
/// ridges (flat to a bound, flat inside, sharp).
struct UnitInterval {
  double lower = 0.0, upper = 1.0;
  bool lower_open = false, upper_open = false;
};
UnitInterval profile_walk(const std::function<double(double)>& chi2_at, double z0, double target, double first);

/// A fit whose parameter sits at the end of its range: how much its profile rises over `span` of
/// the range inward from that end. flat (rise < delta): the data cannot tell the end from values
/// inside it, and the end is no evidence of a value beyond the range (the parameter is bounded on
/// one side only); else the data want the parameter beyond its range (a stand-in).
struct BoundShape {
  bool flat = false;
  double rise = 0.0;  ///< chi2 at span inside the end minus the minimum
};
BoundShape bound_shape(const std::function<double(double)>& chi2_at, double z_end, double chi2_min, double span = 0.1,
                       double delta = 1.0);
/// The same for free parameter k of f (one refit of the others).
BoundShape bound_shape(const Problem& p, const Fitted& f, std::size_t k, double span = 0.1, double delta = 1.0);

/// d w / d theta by central differences on the unit scale (one-sided at a bound).
Eigen::MatrixXd jacobian(const Problem& p, const std::vector<FitParameter>& free, const std::vector<double>& at,
                         const Values& fixed);

}  // namespace gransph::discovery
