#pragma once
// The tests the discrepancy workflow applies to whitened residuals. Each returns its
// statistic and a p-value (the probability of a value at least as extreme under the null).
#include <vector>

namespace gransph::discovery {

/// P(X >= x) for X ~ chi^2 with `dof` degrees of freedom (regularized upper incomplete gamma).
double chi2_sf(double x, double dof);
/// P(Z >= z) for a standard normal Z.
double normal_sf(double z);

struct TestResult {
  double statistic = 0.0, p_value = 1.0;
};

/// Wald-Wolfowitz runs test on the signs of `r` (two-sided, normal approximation): too few runs
/// mean residuals that stay on one side (a systematic misfit). Zeros are dropped.
TestResult runs_test(const std::vector<double>& r);
/// Ljung-Box Q over lags 1..h of `r` (whitened residuals, mean taken as 0): Q = n(n+2) sum
/// rho_k^2/(n-k) ~ chi^2_h.
TestResult ljung_box(const std::vector<double>& r, int h);
/// Holm's step-down adjustment of p-values for multiple testing (order kept).
std::vector<double> holm(const std::vector<double>& p);

}  // namespace gransph::discovery
