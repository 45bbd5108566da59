#include "gransph/discovery/fit.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <functional>
#include <limits>
#include <nlopt.hpp>
#include <optional>

#include "gransph/core/error.hpp"

namespace gransph::discovery {

double from_unit(const FitParameter& p, double z) {
  z = std::clamp(z, 0.0, 1.0);
  return p.scale == Scale::log ? p.lower * std::pow(p.upper / p.lower, z) : p.lower + z * (p.upper - p.lower);
}

double to_unit(const FitParameter& p, double x) {
  const double z =
      p.scale == Scale::log ? std::log(x / p.lower) / std::log(p.upper / p.lower) : (x - p.lower) / (p.upper - p.lower);
  return std::clamp(z, 0.0, 1.0);
}

namespace {

Values with(const Values& fixed, const std::vector<FitParameter>& free, const std::vector<double>& z) {
  Values v = fixed;
  for (std::size_t k = 0; k < free.size(); ++k) v[free[k].name] = from_unit(free[k], z[k]);
  return v;
}

/// The k-th point of the Halton sequence in `dim` dimensions (bases 2, 3, 5, 7, 11, ...).
std::vector<double> halton(int k, std::size_t dim) {
  static constexpr int primes[] = {2, 3, 5, 7, 11, 13, 17, 19, 23, 29};
  std::vector<double> z(dim);
  for (std::size_t d = 0; d < dim; ++d) {
    double f = 1.0, r = 0.0;
    for (int i = k; i > 0; i /= primes[d % 10]) {
      f /= primes[d % 10];
      r += f * (i % primes[d % 10]);
    }
    z[d] = r;
  }
  return z;
}

/// d w / d z on the unit scale.
Eigen::MatrixXd unit_jacobian(const Problem& p, const std::vector<FitParameter>& free, const std::vector<double>& z,
                              const Values& fixed) {
  const auto n = static_cast<Eigen::Index>(p.points());
  Eigen::MatrixXd J(n, static_cast<Eigen::Index>(free.size()));
  // The experiment's derivative_step: small against the parameters' sigma on the unit scale
  // (~1e-4 for a sharp effect), large against the model's round-off (point tier: the return
  // mapping's tolerance 1e-12, step 1e-6; SPH: thousands of explicit steps, step 1e-4).
  const double h = p.experiment().derivative_step;
  // A model run that fails on one side (NumericalError: the law at an extreme of the ranges, met
  // in the two-effect study) makes the difference one-sided from z; failing on both, it throws.
  std::optional<Eigen::VectorXd> centre;
  auto at = [&](const std::vector<double>& zz) -> std::optional<Eigen::VectorXd> {
    try {
      return p.whitened(with(fixed, free, zz));
    } catch (const NumericalError&) {
      return std::nullopt;
    }
  };
  // The 2 m runs are independent: on the SPH tier (a run of seconds) they go to threads, one run
  // a thread (the runs' own loops then serial, OpenMP's nested regions being inactive); the point
  // tier's runs take milliseconds and stay serial (the studies run their seeds on the threads).
  const auto m = static_cast<long>(free.size());
  std::vector<std::optional<Eigen::VectorXd>> runs(static_cast<std::size_t>(2 * m));
  std::vector<std::vector<double>> ups(free.size(), z), dns(free.size(), z);
  for (std::size_t k = 0; k < free.size(); ++k) {
    ups[k][k] = std::min(1.0, z[k] + h);
    dns[k][k] = std::max(0.0, z[k] - h);
  }
  std::exception_ptr error;
#pragma omp parallel for schedule(dynamic) if (p.experiment().tier == Tier::sph && 2 * m > 1)
  for (long i = 0; i < 2 * m; ++i) {
    try {
      const auto k = static_cast<std::size_t>(i / 2);
      runs[static_cast<std::size_t>(i)] = at(i % 2 == 0 ? ups[k] : dns[k]);
    } catch (...) {  // not a NumericalError (at() takes those): rethrown after the loop
#pragma omp critical
      error = std::current_exception();
    }
  }
  if (error) std::rethrow_exception(error);
  for (std::size_t k = 0; k < free.size(); ++k) {
    auto up = ups[k], dn = dns[k];
    auto wu = runs[2 * k], wd = runs[2 * k + 1];
    if (!wu || !wd) {
      if (!centre) centre = p.whitened(with(fixed, free, z));
      if (!wu && !wd) throw NumericalError("fit: the model fails on both sides of parameter " + free[k].name);
      if (!wu) {
        up = z;
        wu = centre;
      } else {
        dn = z;
        wd = centre;
      }
    }
    J.col(static_cast<Eigen::Index>(k)) = (*wu - *wd) / (up[k] - dn[k]);
  }
  return J;
}

}  // namespace

Eigen::MatrixXd jacobian(const Problem& p, const std::vector<FitParameter>& free, const std::vector<double>& at,
                         const Values& fixed) {
  std::vector<double> z;
  for (std::size_t k = 0; k < free.size(); ++k) z.push_back(to_unit(free[k], at[k]));
  Eigen::MatrixXd J = unit_jacobian(p, free, z, fixed);
  for (std::size_t k = 0; k < free.size(); ++k) {  // dz/dtheta
    const auto& f = free[k];
    const double dz = f.scale == Scale::log ? 1.0 / (at[k] * std::log(f.upper / f.lower)) : 1.0 / (f.upper - f.lower);
    J.col(static_cast<Eigen::Index>(k)) *= dz;
  }
  return J;
}

Eigen::VectorXd inverse_column_norms(const Eigen::MatrixXd& J) {
  Eigen::VectorXd inv = Eigen::VectorXd::Zero(J.cols());
  for (Eigen::Index k = 0; k < J.cols(); ++k)
    if (const double n = J.col(k).norm(); n > 0) inv[k] = 1.0 / n;
  return inv;
}

Fitted fit(const Problem& p, const std::vector<FitParameter>& free, const std::vector<double>& start,
           const Values& fixed, int starts) {
  const long e0 = p.evaluations();
  const std::size_t m = free.size();
  // A model run that fails there (NumericalError: an SPH run going unstable at an extreme of a
  // range) is an infinitely bad fit: the search moves away from it.
  auto chi2_at = [&](const std::vector<double>& z) {
    try {
      return p.whitened(with(fixed, free, z)).squaredNorm();
    } catch (const NumericalError&) {
      return std::numeric_limits<double>::infinity();
    }
  };
  std::vector<double> best_z;
  for (std::size_t k = 0; k < m; ++k) best_z.push_back(to_unit(free[k], start[k]));
  double best = m > 0 ? chi2_at(best_z) : 0.0;
  if (m > 0) {
    for (int s = 0; s < starts; ++s) {
      std::vector<double> z = s == 0 ? best_z : halton(s, m);
      // BOBYQA needs two dimensions; one parameter gets a dummy second that the objective ignores.
      const std::size_t dim = std::max<std::size_t>(m, 2);
      nlopt::opt opt(nlopt::LN_BOBYQA, static_cast<unsigned>(dim));
      opt.set_lower_bounds(0.0);
      opt.set_upper_bounds(1.0);
      // Converged to a tenth of the derivative step (1e-7 point, 1e-5 SPH); Gauss-Newton polishes.
      opt.set_xtol_abs(0.1 * p.experiment().derivative_step);
      opt.set_ftol_abs(1e-8);
      opt.set_maxeval(static_cast<int>(150 * m + 50));
      opt.set_initial_step(0.05);
      struct Ctx {
        decltype(chi2_at)* f;
        std::size_t m;
      } ctx{&chi2_at, m};
      opt.set_min_objective(
          [](unsigned, const double* x, double*, void* data) {
            auto* c = static_cast<Ctx*>(data);
            const std::vector<double> z(x, x + c->m);
            const double v = (*c->f)(z);
            return std::isfinite(v) ? v : 1e300;
          },
          &ctx);
      std::vector<double> x(dim, 0.5);
      std::copy(z.begin(), z.end(), x.begin());
      double f = 0;
      try {
        opt.optimize(x, f);
      } catch (const nlopt::roundoff_limited&) {
      } catch (const std::runtime_error&) {
        f = chi2_at(std::vector<double>(x.begin(), x.begin() + static_cast<long>(m)));
      }
      if (f < best) {
        best = f;
        best_z.assign(x.begin(), x.begin() + static_cast<long>(m));
      }
    }
    // Gauss-Newton polish (bounded, halving): least squares converges fast near the minimum.
    for (int it = 0; it < 20; ++it) {
      const Eigen::MatrixXd J = unit_jacobian(p, free, best_z, fixed);
      const Eigen::VectorXd w = p.whitened(with(fixed, free, best_z));
      // w = y - model: d chi2/dz = 2 J^T w with J = dw/dz; Gauss-Newton dz = -(J^T J)^-1 J^T w.
      const Eigen::MatrixXd A = J.transpose() * J + 1e-12 * Eigen::MatrixXd::Identity(static_cast<Eigen::Index>(m),
                                                                                      static_cast<Eigen::Index>(m));
      const Eigen::VectorXd dz = -A.ldlt().solve(J.transpose() * w);
      bool improved = false;
      for (double step = 1.0; step > 1e-3; step *= 0.5) {
        auto z = best_z;
        for (std::size_t k = 0; k < m; ++k) z[k] = std::clamp(z[k] + step * dz[static_cast<Eigen::Index>(k)], 0.0, 1.0);
        const double f = chi2_at(z);
        if (f < best) {
          improved = best - f > 1e-9 * (1 + best);
          best = f;
          best_z = z;
          break;
        }
      }
      if (!improved) break;
    }
  }
  Fitted out;
  out.parameters = free;
  for (std::size_t k = 0; k < m; ++k) out.values.push_back(from_unit(free[k], best_z[k]));
  out.all = with(fixed, free, best_z);
  out.w = p.whitened(out.all);
  out.chi2 = out.w.squaredNorm();
  if (m > 0) {
    out.J = jacobian(p, free, out.values, fixed);
    // (J^T J)^-1 with J's columns equilibrated first: in natural units they differ by up to
    // 1e17 (T_R in s against a cohesion in Pa), so J^T J's condition number reached 1e34 and the
    // pseudo-inverse dropped the small parameter's direction (sigma 1e-33, correlation -1 with
    // T_R: every two-effect fit with rate dependence was refused as compensation).
    const Eigen::VectorXd inv = inverse_column_norms(out.J);
    const Eigen::MatrixXd Jn = out.J * inv.asDiagonal();
    const Eigen::MatrixXd Fn = Jn.transpose() * Jn;
    out.covariance = inv.asDiagonal() * Fn.completeOrthogonalDecomposition().pseudoInverse() * inv.asDiagonal();
    out.correlation = out.covariance;
    for (std::size_t k = 0; k < m; ++k) {
      const double s =
          std::sqrt(std::max(0.0, out.covariance(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(k))));
      out.sigma.push_back(s);
      out.at_bound.push_back(best_z[k] < 1e-3 || best_z[k] > 1.0 - 1e-3);
    }
    for (Eigen::Index a = 0; a < static_cast<Eigen::Index>(m); ++a)
      for (Eigen::Index b = 0; b < static_cast<Eigen::Index>(m); ++b) {
        const double d = out.sigma[static_cast<std::size_t>(a)] * out.sigma[static_cast<std::size_t>(b)];
        out.correlation(a, b) = d > 0 ? out.covariance(a, b) / d : 0.0;
      }
  }
  out.evaluations = p.evaluations() - e0;
  return out;
}

namespace {

/// The other free parameters of `f` than `k`, and their fitted values.
std::pair<std::vector<FitParameter>, std::vector<double>> others_of(const Fitted& f, std::size_t k) {
  std::pair<std::vector<FitParameter>, std::vector<double>> o;
  for (std::size_t j = 0; j < f.parameters.size(); ++j)
    if (j != k) {
      o.first.push_back(f.parameters[j]);
      o.second.push_back(f.values[j]);
    }
  return o;
}

/// chi2 with parameter `k` of `f` at `value` and the others refit from `start` (moved to their
/// optimum); a model that fails there is infinitely far off.
double refit_chi2(const Problem& p, const Fitted& f, std::size_t k, double value,
                  const std::vector<FitParameter>& others, std::vector<double>& start) {
  Values fixed = f.all;
  fixed[f.parameters.at(k).name] = value;
  try {
    if (others.empty()) return p.whitened(fixed).squaredNorm();
    const Fitted g = fit(p, others, start, fixed, 1);
    start = g.values;
    return g.chi2;
  } catch (const NumericalError&) {
    return std::numeric_limits<double>::infinity();
  }
}

}  // namespace

double profile_chi2(const Problem& p, const Fitted& f, std::size_t k, double value) {
  auto [others, start] = others_of(f, k);
  return refit_chi2(p, f, k, value, others, start);
}

UnitInterval profile_walk(const std::function<double(double)>& chi2_at, double z0, double target, double first) {
  UnitInterval out;
  for (const int dir : {-1, 1}) {
    double inside = z0, step = first, outside = z0;
    bool open = true;
    for (int it = 0; it < 40; ++it) {
      const double z = std::clamp(inside + dir * step, 0.0, 1.0);
      if (z == inside) break;  // at the range's end already
      if (chi2_at(z) >= target) {
        outside = z;
        open = false;
        break;
      }
      inside = z;
      if (z == 0.0 || z == 1.0) break;
      step *= 2.0;
    }
    if (!open)
      while (std::abs(outside - inside) > 1e-3 * first) {
        const double mid = 0.5 * (inside + outside);
        (chi2_at(mid) >= target ? outside : inside) = mid;
      }
    (dir < 0 ? out.lower : out.upper) = open ? inside : 0.5 * (inside + outside);
    (dir < 0 ? out.lower_open : out.upper_open) = open;
  }
  return out;
}

BoundShape bound_shape(const std::function<double(double)>& chi2_at, double z_end, double chi2_min, double span,
                       double delta) {
  BoundShape b;
  const double z = z_end > 0.5 ? std::max(0.0, z_end - span) : std::min(1.0, z_end + span);
  b.rise = chi2_at(z) - chi2_min;
  b.flat = b.rise < delta;
  return b;
}

namespace {

/// The first step of a profile walk on the unit scale: the Jacobian's sigma of parameter k (for
/// delta), within [1e-4, 0.1]; 1e-2 where that sigma is 0 or not finite (a flat profile).
double first_step(const Fitted& f, std::size_t k, double delta) {
  const FitParameter& par = f.parameters.at(k);
  const double dz =
      par.scale == Scale::log ? 1.0 / (f.values[k] * std::log(par.upper / par.lower)) : 1.0 / (par.upper - par.lower);
  const double s = std::sqrt(delta) * f.sigma.at(k) * dz;
  return std::isfinite(s) && s > 0 ? std::clamp(s, 1e-4, 0.1) : 1e-2;
}

}  // namespace

ProfileInterval profile(const Problem& p, const Fitted& f, std::size_t k, double delta) {
  const long e0 = p.evaluations();
  const FitParameter& par = f.parameters.at(k);
  // Not a structured binding: a lambda below captures it (clang before 16 refuses that).
  const auto split = others_of(f, k);
  const auto& others = split.first;
  // Each side's refits start from the last point's values (reset at the minimum for the second side).
  std::vector<double> start = split.second;
  double last_z = -1;
  auto chi2_at = [&](double z) {
    if ((last_z - to_unit(par, f.values[k])) * (z - to_unit(par, f.values[k])) < 0) start = split.second;
    last_z = z;
    return refit_chi2(p, f, k, from_unit(par, z), others, start);
  };
  const UnitInterval u = profile_walk(chi2_at, to_unit(par, f.values[k]), f.chi2 + delta, first_step(f, k, delta));
  ProfileInterval out;
  out.lower = from_unit(par, u.lower);
  out.upper = from_unit(par, u.upper);
  out.lower_open = u.lower_open;
  out.upper_open = u.upper_open;
  out.evaluations = p.evaluations() - e0;
  return out;
}

BoundShape bound_shape(const Problem& p, const Fitted& f, std::size_t k, double span, double delta) {
  const FitParameter& par = f.parameters.at(k);
  auto chi2_at = [&](double z) { return profile_chi2(p, f, k, from_unit(par, z)); };
  return bound_shape(chi2_at, to_unit(par, f.values[k]), f.chi2, span, delta);
}

}  // namespace gransph::discovery
