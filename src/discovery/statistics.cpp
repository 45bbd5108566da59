#include "gransph/discovery/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace gransph::discovery {

namespace {

/// Regularized upper incomplete gamma Q(a, x): the series of P for x < a + 1, Lentz's continued
/// fraction for Q otherwise (Abramowitz & Stegun 6.5.29 and 6.5.31).
double gamma_q(double a, double x) {
  if (x <= 0) return 1.0;
  const double lg = std::lgamma(a);
  if (x < a + 1.0) {
    double term = 1.0 / a, sum = term;
    for (int n = 1; n < 10000; ++n) {
      term *= x / (a + n);
      sum += term;
      if (std::abs(term) < 1e-16 * std::abs(sum)) break;
    }
    return std::max(0.0, 1.0 - sum * std::exp(-x + a * std::log(x) - lg));
  }
  const double tiny = 1e-300;
  double b = x + 1.0 - a, c = 1.0 / tiny, d = 1.0 / b, h = d;
  for (int i = 1; i < 10000; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < tiny) d = tiny;
    c = b + an / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::abs(del - 1.0) < 1e-16) break;
  }
  return std::exp(-x + a * std::log(x) - lg) * h;
}

}  // namespace

double chi2_sf(double x, double dof) { return dof <= 0 ? (x > 0 ? 0.0 : 1.0) : gamma_q(0.5 * dof, 0.5 * x); }

double normal_sf(double z) { return 0.5 * std::erfc(z / std::sqrt(2.0)); }

TestResult runs_test(const std::vector<double>& r) {
  double n1 = 0, n2 = 0, runs = 0;
  int last = 0;
  for (const double v : r) {
    if (v == 0) continue;
    const int s = v > 0 ? 1 : -1;
    (s > 0 ? n1 : n2) += 1;
    if (s != last) runs += 1;
    last = s;
  }
  const double n = n1 + n2;
  if (n1 == 0 || n2 == 0) return {-std::sqrt(n), n > 1 ? 2.0 * normal_sf(std::sqrt(n)) : 1.0};
  const double mean = 2.0 * n1 * n2 / n + 1.0;
  const double var = 2.0 * n1 * n2 * (2.0 * n1 * n2 - n) / (n * n * (n - 1.0));
  if (!(var > 0)) return {0.0, 1.0};
  const double z = (runs - mean) / std::sqrt(var);
  return {z, std::min(1.0, 2.0 * normal_sf(std::abs(z)))};
}

TestResult ljung_box(const std::vector<double>& r, int h) {
  const auto n = static_cast<double>(r.size());
  h = std::min<int>(h, static_cast<int>(r.size()) - 1);
  if (h < 1) return {0.0, 1.0};
  double c0 = 0;
  for (const double v : r) c0 += v * v;
  if (!(c0 > 0)) return {0.0, 1.0};
  double q = 0;
  for (int k = 1; k <= h; ++k) {
    double ck = 0;
    for (std::size_t i = static_cast<std::size_t>(k); i < r.size(); ++i)
      ck += r[i] * r[i - static_cast<std::size_t>(k)];
    const double rho = ck / c0;
    q += rho * rho / (n - k);
  }
  q *= n * (n + 2.0);
  return {q, chi2_sf(q, h)};
}

std::vector<double> holm(const std::vector<double>& p) {
  std::vector<std::size_t> order(p.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return p[a] < p[b]; });
  std::vector<double> adj(p.size());
  double running = 0;
  const auto m = static_cast<double>(p.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    running = std::max(running, std::min(1.0, (m - static_cast<double>(k)) * p[order[k]]));
    adj[order[k]] = running;
  }
  return adj;
}

}  // namespace gransph::discovery
