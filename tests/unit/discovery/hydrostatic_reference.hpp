#pragma once
// An independent implementation of the Anand-Gu law of Gailly & Espinosa (2001) on a hydrostatic
// path, D = r I: the data of the discovery workflow's hydrostatic experiments
// (cases/discovery/al2o3_hydrostatic*_experiment.toml) are made with it, never with the law's
// code (it includes nothing of src/materials). Slow and straightforward on purpose: a bisection
// where the law runs Newton, the cap written for an isotropic stress only.
//
// Under an isotropic stress (tau-bar = 0) the Anand-Gu surfaces reduce to
//   - the cap, eq. 22: phi2 = |p - p_c/2| - p_c/2 = p - p_c(eta) for p > p_c/2, with
//     p_c(eta) = B eta^n (eta - eta_m)/(1 - eta) (eq. 23, zero for eta <= eta_m);
//   - the distortion surface, eqs. 4-7, never reached in compression (tau = 0 < s(p));
//   - the tension limit, eq. 26, p >= -(s*/mu) atanh(c(eta)/s*) (the paths here stay in compression).
// Elasticity, eq. 3 (the dense reading): E = E(1) exp(E2 (eta - 1)), nu = nu(1) exp(-nu2 (eta - 1)),
// K = E / (3 (1 - 2 nu)), taken at the step's starting eta.
// Cap flow (eq. 25): the plastic volume strain is -ln(eta/eta_n); the elastic trial
// p_t = p_n - 3 r dt K returns to p = p_c(eta) with p_t - p = K ln(eta/eta_n) (associated flow along
// the hydrostatic axis), solved here by bisection on eta in (eta_n, 1).
// Rate dependence, eqs. 27-29, in their backward-Euler (Duvaut-Lions) form: with w = dt/(dt + T_R),
// p = p_t + w (p_bar - p_t) and ln eta = ln eta_n + w ln(eta_bar/eta_n).
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace gransph::discovery::reference {

struct Params {
  double dense_youngs_modulus = 374e9, dense_poisson_ratio = 0.22;  // Pa, 1 (Table 3, dense reading)
  double e2 = 3.6619, nu2 = 0.18149;                                // eq. 3
  double cap_b = 500e6, cap_n = 5.0, eta_m = 0.3;                   // eq. 23 (Pa, 1, 1)
  double cohesion_a = 10e6, cohesion_m = 3.0, s_star = 500e6;       // eqs. 4 and 8 (Pa, 1, Pa)
  double mu0 = 0.5;                                                 // eq. 9
  double relaxation_time = 1e-13;                                   // T_R, s (eqs. 27-29)
  double eta0 = 0.378;                                              // eq. 25
  /// Not in the law, an effect outside the discovery registry: K = K(eta) (1 + K_p p), a bulk
  /// modulus that changes with the pressure (1/Pa; 0: the law's).
  double bulk_pressure_coefficient = 0.0;
  /// Set a parameter by its case-file key (only those above; any other is an error).
  void set(const std::string& key, double v) {
    if (key == "dense_youngs_modulus")
      dense_youngs_modulus = v;
    else if (key == "dense_poisson_ratio")
      dense_poisson_ratio = v;
    else if (key == "e2")
      e2 = v;
    else if (key == "nu2")
      nu2 = v;
    else if (key == "cap_b")
      cap_b = v;
    else if (key == "cap_n")
      cap_n = v;
    else if (key == "eta_m")
      eta_m = v;
    else if (key == "cohesion_a")
      cohesion_a = v;
    else if (key == "relaxation_time")
      relaxation_time = v;
    else if (key == "bulk_pressure_coefficient")
      bulk_pressure_coefficient = v;
    else if (key == "h_mu" || key == "h_beta") {  // no effect on an isotropic stress (no shear flow)
    } else
      throw std::invalid_argument("reference: no parameter '" + key + "'");
  }
};

struct Segment {
  double rate = 0.0, duration = 0.0;  ///< D = rate I (1/s), s
};

struct Row {
  double t = 0.0, pressure = 0.0, eta = 0.0;  ///< s, Pa (compression positive), 1
};

inline double cap_pressure(const Params& p, double eta) {
  if (eta <= p.eta_m) return 0.0;
  return p.cap_b * std::pow(eta, p.cap_n) * (eta - p.eta_m) / (1.0 - eta);
}

inline double bulk_modulus(const Params& p, double eta) {
  const double E = p.dense_youngs_modulus * std::exp(p.e2 * (eta - 1.0));
  const double nu = p.dense_poisson_ratio * std::exp(-p.nu2 * (eta - 1.0));
  return E / (3.0 * (1.0 - 2.0 * nu));
}

/// The path from rest at eta0, a row every `every` steps of dt (and at t = 0), as the point
/// driver's table has them (each segment runs round(duration / dt) steps).
inline std::vector<Row> run(const Params& p, const std::vector<Segment>& path, double dt, int every) {
  std::vector<Row> out{{0.0, 0.0, p.eta0}};
  double pr = 0.0, eta = p.eta0, t = 0.0;
  long step = 0;
  for (const auto& seg : path) {
    const long n = std::lround(seg.duration / dt);
    for (long k = 0; k < n; ++k) {
      const double K = bulk_modulus(p, eta) * (1.0 + p.bulk_pressure_coefficient * pr);
      const double pt = pr - 3.0 * seg.rate * dt * K;
      double pbar = pt, eta_bar = eta;
      if (pt > cap_pressure(p, eta)) {
        // p_c(e) + K ln(e/eta) - p_t: negative at e = eta, increasing, +inf as e -> 1.
        double lo = eta, hi = 1.0;
        for (int it = 0; it < 200 && hi - lo > 1e-16; ++it) {
          const double mid = 0.5 * (lo + hi);
          (cap_pressure(p, mid) + K * std::log(mid / eta) - pt > 0 ? hi : lo) = mid;
        }
        eta_bar = 0.5 * (lo + hi);
        pbar = cap_pressure(p, eta_bar);
      }
      const double c =
          eta <= p.eta_m ? 0.0 : p.cohesion_a * std::pow(eta, p.cohesion_m) * (eta - p.eta_m) / (1.0 - p.eta_m);
      if (pt < -(p.s_star / p.mu0) * std::atanh(c / p.s_star))
        throw std::runtime_error("reference: the path reaches the tension limit, which it does not implement");
      const double w = dt / (dt + p.relaxation_time);
      pr = pt + w * (pbar - pt);
      eta = eta * std::exp(w * std::log(eta_bar / eta));
      t += dt;
      if (++step % every == 0) out.push_back({t, pr, eta});
    }
  }
  return out;
}

/// The two hydrostatic experiments' paths (the segments of their cases, checked against them by
/// the unit test "the independent hydrostatic reference agrees with gransph point").
struct Path {
  std::string experiment;  ///< under cases/discovery/
  double dt = 1e-9;
  int every = 5;
  std::vector<Segment> segments;
};
inline const std::vector<Path>& paths() {
  static const std::vector<Path> all = {
      // Compaction at D = -1e5 I, a hold (relaxation), then a tenfold faster compaction.
      {"al2o3_hydrostatic_experiment.toml", 1e-9, 5, {{-1e5, 1.5e-6}, {0.0, 3e-7}, {-1e6, 5e-8}}},
      // Compaction, an elastic unload (D = +5e2 I over 20 steps), and a reload past the old cap.
      {"al2o3_hydrostatic_unload_experiment.toml", 1e-9, 1, {{-1e5, 1.2e-6}, {5e2, 2e-8}, {-1e5, 3e-7}}},
  };
  return all;
}

}  // namespace gransph::discovery::reference
