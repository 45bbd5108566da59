#pragma once
// The material-point driver: one material point driven through the very `update` the SPH loop
// calls, along imposed paths (MTest-style). Each path is a piecewise-constant velocity gradient
// whose free components can be solved each step so that chosen stress components follow
// targets (mixed control). The driver integrates density (rho_{n+1} = rho_n exp(-tr D dt)) and
// specific internal energy (e += dt (sigma_n + sigma_{n+1})/2 : D / rho) as the SPH equations
// would, for laws that take them as inputs.
#include <Eigen/Dense>
#include <cmath>
#include <string>
#include <vector>

#include "gransph/core/error.hpp"
#include "gransph/core/tensor.hpp"
#include "gransph/core/types.hpp"
#include "gransph/materials/outputs.hpp"
#include "gransph/materials/update.hpp"

namespace gransph::materials {

enum class PathKind {
  velocity_gradient,                    ///< L given (any, including spin)
  hydrostatic,                          ///< D = rate I
  uniaxial_strain,                      ///< D_xx = rate, other components zero
  simple_shear,                         ///< L_xy = rate (gamma dot), normal strains fixed
  simple_shear_constant_normal_stress,  ///< L_xy = rate, D_yy solved so that sigma_yy = normal_stress
  plane_strain_compression,             ///< D_yy = rate, D_zz = 0, D_xx solved so that sigma_xx = 0
  triaxial,  ///< D_xx = rate, D_yy and D_zz solved so that sigma_yy = sigma_zz = confining_stress
};

struct PathSegment {
  PathKind kind = PathKind::uniaxial_strain;
  double duration = 0.0;          ///< s
  double rate = 0.0;              ///< 1/s
  double normal_stress = 0.0;     ///< Pa (simple_shear_constant_normal_stress), tension positive
  double confining_stress = 0.0;  ///< Pa (triaxial), tension positive
  Mat3 L = Mat3::Zero();          ///< 1/s (velocity_gradient)
};

/// One output row of the driver.
struct PointRow {
  double time = 0.0;
  Mat3 stress = Mat3::Zero();
  double density = 0.0, energy = 0.0;
  std::vector<double> state;  ///< the law's internal variables (Law::state_names)
};

struct PointSettings {
  double dt = 0.0;                 ///< s
  long output_every = 1;           ///< steps between rows
  double mixed_tolerance = 1e-10;  ///< relative tolerance of the mixed-control residual
};

/// "%.6g" of a time (messages: std::to_string would print 3e-7 s as 0.000000).
std::string format_time(double t);

/// Velocity gradient of a path at the given unknown diagonal components (the solved ones).
Mat3 path_velocity_gradient(const PathSegment& s, const std::vector<double>& unknowns);
/// Indices (0..2 on the diagonal) of the components solved by mixed control, and their targets.
std::vector<int> mixed_components(const PathSegment& s);
std::vector<double> mixed_targets(const PathSegment& s);

/// Drive law.update along the segments from `s` (density rho, specific energy e) and return a
/// row every `output_every` steps (and the first and last). Throws NumericalError when mixed
/// control does not converge, naming the step and time, or when the law fails (its
/// failure_message).
template <class Law>
std::vector<PointRow> drive(const Law& law, typename Law::State s, double rho, double e,
                            const std::vector<PathSegment>& segments, const PointSettings& o) {
  std::vector<PointRow> rows;
  double t = 0.0;
  long step = 0;
  auto record = [&]() {
    PointRow r{t, s.stress, rho, e, {}};
    if constexpr (requires { Law::state_names; }) {
      typename Law::State out = s;
      derive_outputs(law, out);
      for (const double v : Law::pack(out)) r.state.push_back(v);
    }
    rows.push_back(r);
  };
  auto inputs = [&](typename Law::State& st) {
    if constexpr (requires { st.density; }) st.density = rho;
    if constexpr (requires { st.energy; }) st.energy = e;
  };
  record();
  for (const auto& seg : segments) {
    const auto comps = mixed_components(seg);
    const auto targets = mixed_targets(seg);
    std::vector<double> u(comps.size(), 0.0);  // solved diagonal rates, warm-started step to step
    const long n = std::max<long>(1, std::lround(seg.duration / o.dt));
    const double dt = seg.duration / static_cast<double>(n);
    for (long k = 0; k < n; ++k) {
      inputs(s);
      // A law that fails stops the drive with its own message.
      auto trial = [&](const std::vector<double>& uu) {
        const Mat3 L = path_velocity_gradient(seg, uu);
        const Mat3 D = 0.5 * (L + L.transpose()), W = 0.5 * (L - L.transpose());
        auto r = law.update(s, D, W, dt);
        if (!r.ok()) throw NumericalError(failure_message(law, s, D, W, dt));
        return r.state;
      };
      auto residual = [&](const typename Law::State& st) {
        std::vector<double> r(comps.size());
        for (std::size_t c = 0; c < comps.size(); ++c) r[c] = st.stress(comps[c], comps[c]) - targets[c];
        return r;
      };
      typename Law::State next = trial(u);
      if (!comps.empty()) {
        // Newton on the free diagonal rates with a finite-difference Jacobian (the law is a black
        // box: the same pure update the SPH loop calls).
        bool ok = false;
        for (int it = 0; it < 50; ++it) {
          // Relative to the stresses in play: the targets, the start of the step, the trial.
          double scale = std::max(s.stress.norm(), next.stress.norm());
          for (const double tv : targets) scale = std::max(scale, std::abs(tv));
          scale = std::max(scale, 1.0);
          const auto r = residual(next);
          double rn = 0;
          for (const double v : r) rn = std::max(rn, std::isfinite(v) ? std::abs(v) : 1e300);
          if (rn <= o.mixed_tolerance * scale) {
            ok = true;
            break;
          }
          const std::size_t m = comps.size();
          Eigen::MatrixXd J(m, m);
          for (std::size_t c = 0; c < m; ++c) {
            auto up = u;
            const double h = 1e-7 * (std::abs(u[c]) + std::abs(seg.rate) + 1.0);
            up[c] += h;
            const auto rp = residual(trial(up));
            for (std::size_t q = 0; q < m; ++q)
              J(static_cast<Eigen::Index>(q), static_cast<Eigen::Index>(c)) = (rp[q] - r[q]) / h;
          }
          Eigen::VectorXd rv(m);
          for (std::size_t q = 0; q < m; ++q) rv[static_cast<Eigen::Index>(q)] = r[q];
          const Eigen::VectorXd du = J.fullPivLu().solve(rv);
          // Backtracking: the stress is only piecewise smooth in the rates (yield onsets).
          double step = 1.0;
          for (int ls = 0; ls < 12; ++ls, step *= 0.5) {
            auto uu = u;
            for (std::size_t c = 0; c < m; ++c) uu[c] -= step * du[static_cast<Eigen::Index>(c)];
            const auto cand = trial(uu);
            double cn = 0;
            for (const double v : residual(cand)) cn = std::max(cn, std::isfinite(v) ? std::abs(v) : 1e300);
            if (cn < rn || ls == 11) {
              u = uu;
              next = cand;
              break;
            }
          }
        }
        if (!ok)
          throw NumericalError("point driver: mixed control did not converge at step " + std::to_string(step) +
                               ", t = " + format_time(t) + " s");
      }
      if (!next.stress.allFinite())
        throw NumericalError("point driver: non-finite stress at step " + std::to_string(step) +
                             ", t = " + format_time(t) + " s");
      const Mat3 L = path_velocity_gradient(seg, u);
      const Mat3 D = 0.5 * (L + L.transpose());
      const double rho_next = rho * std::exp(-D.trace() * dt);
      e += dt * ddot(0.5 * (s.stress + next.stress), D) / (0.5 * (rho + rho_next));
      rho = rho_next;
      s = next;
      t += dt;
      ++step;
      if (step % o.output_every == 0 || (k + 1 == n && &seg == &segments.back())) record();
    }
  }
  return rows;
}

}  // namespace gransph::materials
