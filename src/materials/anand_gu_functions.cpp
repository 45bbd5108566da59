#include "gransph/materials/anand_gu_functions.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "gransph/core/power.hpp"

namespace gransph::materials::anand_gu {

void validate(const Params& p) {
  if (auto v = check_rows(p, kParameters)) throw_violation(v);
  throw_violation(check_relations(p, kRelations));
}

Moduli elastic_moduli(const Params& p, double eta) {
  // eq. 3 with E(1) = E_dense and nu(1) = nu_dense, Table 3's values read as the fully dense ones
  // (cases/materials/README.md): E1 = E_dense exp(-E2), nu1 = nu_dense exp(nu2).
  const double E = p.dense_youngs_modulus * std::exp(p.e2 * (eta - 1.0));
  const double nu = p.dense_poisson_ratio * std::exp(-p.nu2 * (eta - 1.0));
  const double K = E / (3.0 * (1.0 - 2.0 * nu)), G = E / (2.0 * (1.0 + nu));
  return {E, nu, K, G, K - 2.0 * G / 3.0};
}

double cohesion(const Params& p, double eta) {  // eq. 8
  if (eta <= p.eta_m) return 0.0;
  return p.cohesion_a * power(eta, p.cohesion_m) * (eta - p.eta_m) / (1.0 - p.eta_m);
}

double cap_pressure(const Params& p, double eta) {  // eq. 23, unbounded as eta -> 1
  if (eta <= p.eta_m) return 0.0;
  if (eta >= 1.0) return std::numeric_limits<double>::infinity();
  return p.cap_b * power(eta, p.cap_n) * (eta - p.eta_m) / (1.0 - eta);
}

double cap_pressure_log_slope(const Params& p, double eta) {  // d ln p_c / d eta of eq. 23
  if (eta <= p.eta_m) return 0.0;
  if (eta >= 1.0) return std::numeric_limits<double>::infinity();
  return p.cap_n / eta + 1.0 / (eta - p.eta_m) + 1.0 / (1.0 - eta);
}

double cap_pressure_slope(const Params& p, double eta) {
  if (eta <= p.eta_m) return 0.0;
  return cap_pressure(p, eta) * cap_pressure_log_slope(p, eta);
}

double saturation_friction(const Params& p, double eta) {  // eq. 11
  return eta > p.eta_cr ? p.mu_cv + p.b * power(eta - p.eta_cr, p.q) : p.mu_cv;
}

double friction_hardening(const Params& p, double mu, double eta) {  // eq. 10
  const double x = 1.0 - mu / saturation_friction(p, eta);
  return p.h_mu * std::pow(std::abs(x), p.p_exp) * (x > 0 ? 1.0 : (x < 0 ? -1.0 : 0.0));
}

double dilatancy(const Params& p, double mu) { return p.h_beta * (mu - p.mu_cv); }  // eq. 14

double cohesion_slope(const Params& p, double eta) {  // d/deta of eq. 8
  if (eta <= p.eta_m) return 0.0;
  return p.cohesion_a * (p.cohesion_m * power(eta, p.cohesion_m - 1.0) * (eta - p.eta_m) + power(eta, p.cohesion_m)) /
         (1.0 - p.eta_m);
}

std::array<double, 2> friction_hardening_slopes(const Params& p, double mu, double eta) {  // eqs. 10-11
  const double ms = saturation_friction(p, eta);
  const double x = 1.0 - mu / ms;
  // d/dx [|x|^p sgn x] = p |x|^(p-1)
  const double g = p.h_mu * p.p_exp * std::pow(std::abs(x), p.p_exp - 1.0);
  const double dms = eta > p.eta_cr ? p.b * p.q * power(eta - p.eta_cr, p.q - 1.0) : 0.0;
  return {-g / ms, g * mu / (ms * ms) * dms};
}

double shear_strength(const Params& p, double sigma, double mu, double c) {  // eq. 4
  return c + p.s_star * tanh_sech2(mu * sigma / p.s_star).t;
}

double tension_limit(const Params& p, double mu, double c) {  // eq. 26 (atanh reading)
  return -(p.s_star / mu) * std::atanh(c / p.s_star);
}

Distortion distortion(const Params& p, const std::array<double, 3>& s, double mu, double c, Corner corner,
                      double start) {
  const double s1 = s[0], s3 = s[2];
  const double d = s1 - s3, mid = 0.5 * (s1 + s3);
  // sigma = -mid - (d/2) sin(phi(sigma)): the maximiser of tau - s over the plane angle (eq. 7).
  // Solved by Newton on g(sigma) = sigma + mid + (d/2) sin(atan(mu~(sigma))), whose slope is
  // 1 - O(mu^2 d / s*), safeguarded by bisection: |sin(phi)| < 1 brackets the root in
  // [-mid - d/2, -mid + d/2], and a Newton step that leaves the bracket (or a slope <= 0.1, as
  // at mu ~ 1 and GPa stresses, where plain Newton cycled) is replaced by the midpoint.
  // With x = mu sigma/s*, tanh(x) and sech^2(x) come from one exp per iterate (tanh_sech2).
  const double scale = std::abs(mid) + 0.5 * d + p.s_star;
  double lo = -mid - 0.5 * d, hi = -mid + 0.5 * d;
  double sigma = std::isfinite(start) && start > lo && start < hi ? start : -mid;
  TanhSech2 th{};
  bool converged = false;
  for (int it = 0; it < 200 && !converged; ++it) {
    // g = sigma + mid + (d/2) mt/sqrt(1 + mt^2), mt = mu sech^2(x);
    // g' = 1 + (d/2) (1 + mt^2)^(-3/2) dmt/dsigma, dmt/dsigma = -2 (mu^2/s*) sech^2(x) tanh(x).
    th = tanh_sech2(mu * sigma / p.s_star);
    const double mt = mu * th.sech2;
    const double inv_root = 1.0 / std::sqrt(1.0 + mt * mt);
    const double gs = sigma + mid + 0.5 * d * mt * inv_root;
    if (gs == 0.0) {  // (d = 0 ends here)
      converged = true;
      break;
    }
    (gs > 0 ? hi : lo) = sigma;
    const double dmt = -2.0 * mu * mu / p.s_star * th.sech2 * th.t;
    const double slope = 1.0 + 0.5 * d * dmt * (inv_root * inv_root * inv_root);
    const double newton = slope > 0.1 ? sigma - gs / slope : lo - 1.0;
    // Newton's error after a step delta is about |g''/(2 g')| delta^2 <= 1e-7 delta^2 / Pa (|g''| <=
    // 2 d mu^3 (1 + mu) / s*^2, at d = 2 GPa and mu = 1; g' > 0.5); a step below 1e-8 of the scale
    // leaves an error below 1e-14 of it: `newton` is the root to the tolerance of a confirming
    // iteration, without it (at a smaller slope the step itself must be below 1e-14). tanh and
    // sech^2 there by their Taylor series to second order in the step (exact to round-off)
    // instead of one more exp.
    if (std::abs(newton - sigma) <= (slope > 0.5 ? 1e-8 : 1e-14) * scale) {
      const double h = mu * (newton - sigma) / p.s_star, t = th.t, s2 = th.sech2;
      th = {t + s2 * h * (1.0 - t * h), s2 * (1.0 - 2.0 * t * h + (3.0 * t * t - 1.0) * h * h)};
      sigma = newton;
      converged = true;
      break;
    }
    if (!(newton > lo && newton < hi)) {  // bisection
      sigma = 0.5 * (lo + hi);
      if (hi - lo <= 1e-14 * scale) break;
      continue;
    }
    sigma = newton;
  }
  if (!converged) th = tanh_sech2(mu * sigma / p.s_star);  // a bisection's end (or 200 iterations)
  const double t = th.t;
  const double mt = mu * th.sech2;
  // The critical plane xi = pi/4 + phi/2, phi = atan(mu~) (eq. 7), enters only through
  // sin(2 xi) = cos(phi), sin^2(xi) = (1 + sin(phi))/2 and cos^2(xi) = (1 - sin(phi))/2.
  const double cos_phi = 1.0 / std::sqrt(1.0 + mt * mt), sin_phi = mt * cos_phi;
  Distortion out;
  out.sigma = sigma;
  out.mu_tilde = mt;
  out.tanh_x = t;
  out.sech2_x = th.sech2;
  out.tau = 0.5 * cos_phi * d;              // eq. 5
  out.phi1 = out.tau - (c + p.s_star * t);  // eq. 4: s(sigma) = c + s* tanh(mu sigma/s*)
  const double a = 0.5 * cos_phi, sn2 = 0.5 * (1.0 + sin_phi), cs2 = 0.5 * (1.0 - sin_phi);
  switch (corner) {
    case Corner::none:  // eqs. 16-17
      out.P = {a, 0.0, -a};
      out.N = {sn2, 0.0, cs2};
      break;
    case Corner::lower_edge:  // s2 = s3: P of eq. 18; N of eq. 19 without its leading 1/2 (trace 1)
      out.P = {a, -0.5 * a, -0.5 * a};
      out.N = {sn2, 0.5 * cs2, 0.5 * cs2};
      break;
    case Corner::upper_edge:  // s1 = s2: P of eq. 20; N of eq. 21 without its leading 1/2 (trace 1)
      out.P = {0.5 * a, 0.5 * a, -a};
      out.N = {0.5 * sn2, 0.5 * sn2, cs2};
      break;
  }
  return out;
}

double distortion_bound(const Params& p, const std::array<double, 3>& s, double mu, double c) {
  if (!(s[0] <= 0.0) || !(mu > 0.0)) return std::numeric_limits<double>::infinity();
  const double lo = -s[0], hi = -s[2], centre = 0.5 * (lo + hi), radius = 0.5 * (hi - lo);
  const double s_lo = shear_strength(p, lo, mu, c);
  if (!(radius > 0.0)) return -s_lo;  // a point circle: tau = 0
  const double k = (shear_strength(p, hi, mu, c) - s_lo) / (hi - lo);
  return radius * std::sqrt(1.0 + k * k) - (s_lo + k * (centre - lo));
}

PlaneFlow plane_flow(const Params& p, double s_a, double s_b, double mu, double c, double start) {
  return plane_flow(p, s_a, s_b, mu, distortion(p, {s_a, 0.5 * (s_a + s_b), s_b}, mu, c, Corner::none, start));
}

PlaneFlow plane_flow(const Params& p, double s_a, double s_b, double mu, const Distortion& d) {
  const double sigma = d.sigma, mt = d.mu_tilde, dd = s_a - s_b;
  const double t = d.tanh_x, sech2 = d.sech2_x, x = mu * sigma / p.s_star;
  const double cos_phi = 1.0 / std::sqrt(1.0 + mt * mt), sin_phi = mt * cos_phi, cos3 = cos_phi * cos_phi * cos_phi;
  // sigma's equation g = sigma + (s_a + s_b)/2 + (d/2) sin(phi(mu~(sigma, mu))) = 0.
  const double m_s = -2.0 * mu * mu / p.s_star * sech2 * t;  // d mu~/d sigma at fixed mu
  const double m_mu = sech2 * (1.0 - 2.0 * x * t);           // d mu~/d mu at fixed sigma
  const double g_s = 1.0 + 0.5 * dd * cos3 * m_s;
  const double ds_da = -(0.5 + 0.5 * sin_phi) / g_s, ds_db = -(0.5 - 0.5 * sin_phi) / g_s;
  const double ds_dmu = -0.5 * dd * cos3 * m_mu / g_s;
  const double dmt_da = m_s * ds_da, dmt_db = m_s * ds_db, dmt_dmu = m_s * ds_dmu + m_mu;
  PlaneFlow f;
  f.phi1 = d.phi1;
  f.sigma = sigma;
  const double a = 0.5 * cos_phi, sn2 = 0.5 * (1.0 + sin_phi), cs2 = 0.5 * (1.0 - sin_phi);
  f.dphi_da = a + mt * sn2;
  f.dphi_db = -a + mt * cs2;
  f.dphi_dmu = -sigma * sech2;
  // V = P + beta N on (a, b): (a + beta sn2, -a + beta cs2); d/d mu~ of a, sn2, cs2:
  const double beta = dilatancy(p, mu);
  const double da = -0.5 * sin_phi * cos_phi * cos_phi, dsn = 0.5 * cos3, dcs = -0.5 * cos3;
  const double Va = a + beta * sn2, Vb = -a + beta * cs2;
  const double nrm = std::sqrt(Va * Va + Vb * Vb);
  f.M_a = Va / nrm;
  f.M_b = Vb / nrm;
  const double dVa_dmt = da + beta * dsn, dVb_dmt = -da + beta * dcs;
  // dM = (dV - M (M . dV)) / |V|
  auto dM = [&](double dVa, double dVb, double& oa, double& ob) {
    const double proj = f.M_a * dVa + f.M_b * dVb;
    oa = (dVa - f.M_a * proj) / nrm;
    ob = (dVb - f.M_b * proj) / nrm;
  };
  dM(dVa_dmt * dmt_da, dVb_dmt * dmt_da, f.dMa_da, f.dMb_da);
  dM(dVa_dmt * dmt_db, dVb_dmt * dmt_db, f.dMa_db, f.dMb_db);
  dM(dVa_dmt * dmt_dmu + p.h_beta * sn2, dVb_dmt * dmt_dmu + p.h_beta * cs2, f.dMa_dmu, f.dMb_dmu);
  return f;
}

Cap cap(const Params& p, const std::array<double, 3>& s, double eta, bool extended, bool derivatives) {
  Cap out;
  const double mean = (s[0] + s[1] + s[2]) / 3.0;
  out.p_bar = -mean;
  const std::array<double, 3> dev{s[0] - mean, s[1] - mean, s[2] - mean};
  out.tau_bar = std::sqrt(0.5 * (dev[0] * dev[0] + dev[1] * dev[1] + dev[2] * dev[2]));
  const double pc = cap_pressure(p, eta);
  if (!(out.p_bar > 0.5 * pc) && !extended) {
    out.phi2 = -std::numeric_limits<double>::infinity();
    out.M2 = {0.0, 0.0, 0.0};
    return out;
  }
  const double M = p.cap_shape;
  const bool clipped = !(out.p_bar - 0.5 * pc > 0.0);
  const double a = clipped ? 0.0 : out.p_bar - 0.5 * pc, b = out.tau_bar / M;
  const double R = std::max(std::sqrt(a * a + b * b), 1e-300);
  out.phi2 = R - 0.5 * pc;  // eq. 22
  // d phi2/d sigma_i = [a d p_bar/d sigma_i + b/M d tau_bar/d sigma_i] / R, with
  // d p_bar/d sigma_i = -1/3 and d tau_bar/d sigma_i = dev_i / (2 tau_bar).
  const double A = clipped ? 0.0 : -1.0 / 3.0;
  std::array<double, 3> B{0.0, 0.0, 0.0};
  for (std::size_t i = 0; i < 3; ++i) {
    if (out.tau_bar > 0) B[i] = dev[i] / (2.0 * out.tau_bar * M);
    out.M2[i] = (a * A + b * B[i]) / R;
  }
  if (!derivatives) return out;
  // The derivatives (struct comment): d tau-bar_i/d s_j = (delta_ij - 1/3)/(2 tau-bar) - t_i t_j/tau-bar,
  // t_i = dev_i/(2 tau-bar), so dB_i/ds_j = [(delta_ij - 1/3)/(2 tau-bar) - M^2 B_i B_j/tau-bar]/M.
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 3; ++j) {
      const double dB =
          out.tau_bar > 0
              ? (((i == j ? 1.0 : 0.0) - 1.0 / 3.0) / (2.0 * out.tau_bar) - M * M * B[i] * B[j] / out.tau_bar) / M
              : 0.0;
      out.dM2_ds[i][j] = (A * A + B[i] * B[j] + b * dB - out.M2[i] * out.M2[j]) / R;
    }
  const double dpc = eta > p.eta_m ? pc * cap_pressure_log_slope(p, eta) : 0.0, da = clipped ? 0.0 : -0.5 * dpc;
  for (std::size_t i = 0; i < 3; ++i) out.dM2_deta[i] = da * (A - out.M2[i] * a / R) / R;
  out.dphi2_deta = a * da / R - 0.5 * dpc;
  return out;
}

}  // namespace gransph::materials::anand_gu
