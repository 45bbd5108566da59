#pragma once
// Weighted least squares over bounded law parameters (issue 6): chi^2 = |w|^2 of the whitened
// residuals, minimised by NLopt (BOBYQA, derivative free, bounded) from several starts on the
// unit cube of the parameters' scales, then polished by Gauss-Newton steps; the covariance is
// (J^T J)^-1 with J the whitened Jacobian.
#include <Eigen/Dense>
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
  Values all;                  ///< every value the model ran with (fixed ones included)
};

/// Fit `free` (starting at `start`, values in natural units) with `fixed` held; `starts` starts:
/// `start`, then points of a Halton sequence. With no free parameter: the model at `fixed`.
Fitted fit(const Problem& p, const std::vector<FitParameter>& free, const std::vector<double>& start,
           const Values& fixed, int starts);

/// d w / d theta by central differences on the unit scale (one-sided at a bound).
Eigen::MatrixXd jacobian(const Problem& p, const std::vector<FitParameter>& free, const std::vector<double>& at,
                         const Values& fixed);

}  // namespace gransph::discovery
