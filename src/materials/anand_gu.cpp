#include "gransph/materials/anand_gu.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "gransph/core/error.hpp"
#include "gransph/core/principal.hpp"
#include "gransph/core/tensor.hpp"
#include "gransph/materials/objective.hpp"

namespace gransph::materials {

using namespace anand_gu;
using Arr3 = std::array<double, 3>;

namespace {

/// A surface of the active set: a distortion plane of principal pair (a, b), a > b in value, or the cap.
struct Surface {
  bool is_cap;
  int a, b;
};

constexpr Surface kP13{false, 0, 2}, kP12{false, 0, 1}, kP23{false, 1, 2}, kCap{true, 0, 0};

struct SurfaceEval {
  double F;
  Arr3 M;  ///< flow direction in the principal frame
};

struct Candidate {
  std::vector<Surface> surfaces;
  AnandGu::Active active;
};

const std::vector<Candidate>& candidates() {
  static const std::vector<Candidate> c = {
      {{kP13}, AnandGu::main_plane},
      {{kCap}, AnandGu::cap},
      {{kP13, kCap}, AnandGu::main_plane_cap},
      {{kP13, kP23}, AnandGu::upper_edge},
      {{kP13, kP12}, AnandGu::lower_edge},
      {{kP13, kP23, kCap}, AnandGu::upper_edge_cap},
      {{kP13, kP12, kCap}, AnandGu::lower_edge_cap},
  };
  return c;
}

}  // namespace

AnandGu::AnandGu(const Params& p) : p_(p), eta0_(p.initial_relative_density) { validate(p); }

AnandGu::AnandGu(const Params& p, double initial_eta) : p_(p), eta0_(initial_eta) {
  p_.initial_relative_density = initial_eta;
  validate(p_);
}

AnandGu::State AnandGu::initial_state() const {
  State s;
  s.eta = eta0_;
  s.mu = p_.mu0;
  s.phi2 = -std::numeric_limits<double>::infinity();
  return s;
}

namespace {

/// Which surfaces an accepted return must satisfy: all of them, or (for the split fallback) only
/// the distortion planes or only the cap.
enum class Scope { all, cone, cap };

/// The main plane's solution distortion(p, s, mu, c, Corner::none) from its cold start, with the
/// numbers it was computed from: update()'s elastic test computes it at the trial, and the first
/// residual of a return from that trial needs the same solution (solve_set reuses it when its
/// inputs are the same numbers, bit for bit: then the result is too).
struct KnownPlane {
  bool valid = false;
  double s1 = 0, s3 = 0, mu = 0, c = 0;
  Distortion d{};
  bool matches(double s1_, double s3_, double mu_, double c_) const {
    auto same = [](double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); };
    return valid && same(s1, s1_) && same(s3, s3_) && same(mu, mu_) && same(c, c_);
  }
};

/// phi1 for a test phi1 <= tol: the cheap bound where it already passes, the Newton solve
/// otherwise (in compaction the bound settles most tests); `known`, if given, receives the solve.
double phi1_for_test(const StepParams& p, const Arr3& s, double mu, double c, double tol, KnownPlane* known = nullptr) {
  const double bound = distortion_bound(p, s, mu, c);
  if (bound <= tol) return bound;
  const Distortion d = distortion(p, s, mu, c, Corner::none);
  if (known) *known = {true, s[0], s[2], mu, c, d};
  return d.phi1;
}

/// phi1 on the main plane and phi2. The planes (1,2) and (2,3) need no check: their Mohr circles
/// lie inside that of (1,3) and s(sigma) rises with sigma, so their phi1 never exceeds the main
/// plane's (unit test "the main plane (1,3) bounds the others").
struct Yield {
  double phi1, phi2;  ///< phi1 as phi1_for_test(tol)
};
Yield all_F(const StepParams& p, const Arr3& s, double mu, double eta, double tol) {
  return {phi1_for_test(p, s, mu, cohesion(p, eta), tol), cap(p, s, eta).phi2};
}

bool admissible_F(const Yield& F, Scope scope, double ftol) {
  const bool cone = !(std::isfinite(F.phi1) && F.phi1 > ftol), capped = !(std::isfinite(F.phi2) && F.phi2 > ftol);
  return scope == Scope::cone ? cone : (scope == Scope::cap ? capped : cone && capped);
}

double stress_scale(const StepParams& p, const Arr3& trial) {
  return std::max({std::abs(trial[0]), std::abs(trial[2]), p.s_star});
}

/// Koiter (multiplier >= 0), eta in (0, 1), an active cap on its defined branch p-bar > p_c/2
/// (eq. 22), the ordering the set assumes, and every surface <= 0 at the returned state.
/// `main_phi1`: the main plane's phi1 at the returned state where the return solved it to
/// |phi1| < 1e-12 S (the plane in the active set). Where sigma's equation has a single root
/// (single_critical_plane) a fresh solve finds the same root to round-off, |phi1| << tol, and
/// the test passes either way: the value is used instead of the solve (a quarter of the
/// distortion solves of the cylinder run).
bool admissible(const StepParams& p, const AnandGu::Return& r, double dgamma_min, bool cap_active, double S,
                Scope scope, std::optional<double> main_phi1 = std::nullopt) {
  const double tol = 1e-9 * S;
  bool ok = r.eta > 0 && r.eta < 1 && dgamma_min >= -1e-14;
  if (cap_active) ok = ok && -(r.s[0] + r.s[1] + r.s[2]) / 3.0 > 0.5 * cap_pressure(p, r.eta);
  ok = ok && r.s[0] >= r.s[1] - tol && r.s[1] >= r.s[2] - tol;
  if (!ok) return false;
  if (main_phi1 && single_critical_plane(p, r.s[0] - r.s[2], r.mu))
    return admissible_F({*main_phi1, cap(p, r.s, r.eta).phi2}, scope, tol);
  return admissible_F(all_F(p, r.s, r.mu, r.eta, tol), scope, tol);
}

/// The cap alone (eqs. 22-25), reduced to two scalars. The associated flow keeps the trial
/// deviator's direction; with x = dgamma2 / R (R the cap radius) and the moduli K, G of eta_n:
///   a = p-bar - p_c/2 = (p-bar_trial - p_c(eta)/2) / (1 + K x),  tau-bar = tau-bar_trial / (1 + G x / M^2),
///   ln eta = ln eta_n + x a  (eq. 25: the plastic volume strain is -x a),
///   sqrt(a^2 + (tau-bar/M)^2) = p_c(eta)/2  (phi2 = 0, eq. 22).
/// Newton on (x, ln eta) with the analytic Jacobian; mu is unchanged (no distortion flow).
std::optional<AnandGu::Return> cap_return(const StepParams& p, const Moduli& mod, const Arr3& trial, double mu_n,
                                          double eta_n, Scope scope) {
  const double S = stress_scale(p, trial), M = p.cap_shape;
  const double mean_t = (trial[0] + trial[1] + trial[2]) / 3.0, pbar_t = -mean_t;
  const Arr3 dev_t{trial[0] - mean_t, trial[1] - mean_t, trial[2] - mean_t};
  const double tau_t = std::sqrt(0.5 * (dev_t[0] * dev_t[0] + dev_t[1] * dev_t[1] + dev_t[2] * dev_t[2]));
  const double yn = std::log(eta_n);
  // Newton on (u, ln eta) with u = 1/(1 + K x) instead of x: the residuals are the
  // same, but g1 is linear in u and tau-bar a bounded Mobius function of it, where in x both are
  // hyperbolas and Newton from x = 0 only doubled 1 + K x per iteration on the returns that need
  // K x >> 1 (the powder column: 7 iterations a return). With r = G/(M^2 K) and A = p-bar_trial - p_c/2:
  //   a = A u,  tau-bar = tau-bar_trial u / (r + (1 - r) u),  g1 = ln eta - ln eta_n - (1 - u) A / K.
  const double r = mod.G / (M * M * mod.K);
  double u = 1.0, y = yn;
  struct Eval {
    double g1, g2, A, a, tau, R, pc, eta;
  };
  auto eval = [&](double uu, double yy) {
    Eval e;
    e.eta = std::exp(yy);
    e.pc = cap_pressure(p, e.eta);
    e.A = pbar_t - 0.5 * e.pc;
    e.a = e.A * uu;
    e.tau = tau_t * uu / (r + (1.0 - r) * uu);
    e.R = std::sqrt(e.a * e.a + e.tau * e.tau / (M * M));
    e.g1 = yy - yn - (1.0 - uu) * e.A / mod.K;
    e.g2 = (e.R - 0.5 * e.pc) / S;
    return e;
  };
  auto norm = [](const Eval& e) { return std::max(std::abs(e.g1), std::abs(e.g2)); };
  Eval e = eval(u, y);
  bool converged = false;
  for (int it = 0; it < 60; ++it) {
    if (!std::isfinite(e.g1) || !std::isfinite(e.g2)) return std::nullopt;
    if (norm(e) < 1e-13) {
      converged = true;
      break;
    }
    const double dpc_dy = e.pc * cap_pressure_log_slope(p, e.eta) * e.eta, dA_dy = -0.5 * dpc_dy;
    const double den = r + (1.0 - r) * u, dtau_du = tau_t * r / (den * den);
    const double R = std::max(e.R, 1e-300);
    const double j11 = e.A / mod.K, j12 = 1.0 - (1.0 - u) * dA_dy / mod.K;
    const double j21 = (e.a * e.A + e.tau * dtau_du / (M * M)) / (R * S),
                 j22 = (e.a * u * dA_dy / R - 0.5 * dpc_dy) / S;
    const double det = j11 * j22 - j12 * j21;
    if (!(std::abs(det) > 0)) return std::nullopt;
    const double du = (-e.g1 * j22 + j12 * e.g2) / det, dy = (-j11 * e.g2 + j21 * e.g1) / det;
    // Keep u > 0 (finite x): at most 9/10 of the way to 0. (u > 1, x < 0, is a negative
    // multiplier, which admissible() rejects.)
    double step = 1.0;
    if (u + du <= 0.0) step = 0.9 * u / -du;
    Eval en = eval(u + step * du, y + step * dy);
    for (int ls = 0; ls < 8 && !(norm(en) <= norm(e)); ++ls) {
      step *= 0.5;
      en = eval(u + step * du, y + step * dy);
    }
    u += step * du;
    y += step * dy;
    e = en;
  }
  if (!converged) return std::nullopt;
  const double x = (1.0 / u - 1.0) / mod.K, shrink = u / (r + (1.0 - r) * u), pbar = e.a + 0.5 * e.pc;
  AnandGu::Return out{{-pbar + shrink * dev_t[0], -pbar + shrink * dev_t[1], -pbar + shrink * dev_t[2]},
                      mu_n,
                      e.eta,
                      0.0,
                      x * e.R,
                      AnandGu::cap};
  if (!(e.a > 0) || !admissible(p, out, x, true, S, scope)) return std::nullopt;
  return out;
}

/// The solution of a x = b by Gaussian elimination with partial pivoting: Eigen 3.4's
/// PartialPivLU (its unblocked factorisation: the first largest |pivot|, the rows swapped, the
/// column divided by the pivot, the rank-1 update of the corner) written out for a fixed size,
/// the same operations in the same order, then Eigen's own permutation and triangular solves,
/// as PartialPivLU::solve does them: the same bits. Its loops over corner blocks of runtime size
/// were a tenth of the laws' time in the cylinder run; these the compiler unrolls.
template <int n>
Eigen::Matrix<double, n, 1> lu_solve(Eigen::Matrix<double, n, n> a, Eigen::Matrix<double, n, 1> b) {
  std::array<int, n> swap_with{};
  for (int k = 0; k < n - 1; ++k) {
    int pivot = k;
    double biggest = std::abs(a(k, k));
    for (int i = k + 1; i < n; ++i)
      if (std::abs(a(i, k)) > biggest) {
        biggest = std::abs(a(i, k));
        pivot = i;
      }
    swap_with[static_cast<std::size_t>(k)] = pivot;
    if (biggest != 0.0) {
      if (pivot != k) a.row(k).swap(a.row(pivot));
      const double akk = a(k, k);
      for (int i = k + 1; i < n; ++i) a(i, k) /= akk;
    }
    for (int j = k + 1; j < n; ++j)
      for (int i = k + 1; i < n; ++i) a(i, j) -= a(i, k) * a(k, j);
  }
  for (int k = 0; k < n - 1; ++k) std::swap(b[k], b[swap_with[static_cast<std::size_t>(k)]]);
  a.template triangularView<Eigen::UnitLower>().solveInPlace(b);
  a.template triangularView<Eigen::Upper>().solveInPlace(b);
  return b;
}

/// Solve one active set of K surfaces by Newton's method from the trial (start values mu_n,
/// eta_n; elastic moduli `mod`, fixed through the step); the result if it is admissible in
/// `scope`. 3 + K + 2 unknowns: fixed-size matrices (Eigen unrolls their LU; the dynamic-size
/// LU was a tenth of the cylinder run).
template <int K>
std::optional<AnandGu::Return> solve_set(const StepParams& p_, const Moduli& mod, const Arr3& trial, double mu_n,
                                         double eta_n, const Candidate& cand, Scope scope, const KnownPlane& known) {
  const double S = stress_scale(p_, trial);
  constexpr int k = K;
  constexpr int n = 3 + k + 2;  // stresses, multipliers, mu, ln eta
  using Vector = Eigen::Matrix<double, n, 1>;
  using Matrix = Eigen::Matrix<double, n, n>;
  // Unknowns scaled: x = [s/S, dgamma, mu, ln eta].
  Vector x;
  for (int i = 0; i < 3; ++i) x[i] = trial[static_cast<std::size_t>(i)] / S;
  for (int j = 0; j < k; ++j) x[3 + j] = 0.0;
  const double ln_eta_n = std::log(eta_n);
  x[3 + k] = mu_n;
  x[4 + k] = ln_eta_n;
  bool bad = false;
  // Newton with the analytic Jacobian, from the derivatives of the planes (plane_flow) and of the
  // cap (cap(), extended across p-bar = p_c/2); the residual is linear in the multipliers.
  // Of the last residual evaluation: the flow tensors, h(mu), the surfaces' derivatives, and eta.
  std::array<Arr3, 3> flows{};
  std::array<PlaneFlow, 3> planes{};
  Cap capv{};
  double hardening = 0.0, last_eta = eta_n;
  auto residual = [&](const Vector& y) {
    Vector r;
    const Arr3 s{y[0] * S, y[1] * S, y[2] * S};
    const double mu = y[3 + k], eta = std::exp(y[4 + k]);
    last_eta = eta;
    const double c = cohesion(p_, eta);
    Arr3 flow{0, 0, 0};
    double dg1 = 0, trflow = 0;
    for (int j = 0; j < k; ++j) {
      const Surface& sf = cand.surfaces[static_cast<std::size_t>(j)];
      SurfaceEval e;
      if (!sf.is_cap) {
        // Newton for the critical plane from the last evaluation's (a nearby stress).
        // The first evaluation (f.sigma NaN: the cold start) of the main plane at known's numbers: known's solution.
        PlaneFlow& f = planes[static_cast<std::size_t>(j)];
        if (sf.a == 0 && sf.b == 2 && std::isnan(f.sigma) && known.matches(s[0], s[2], mu, c))
          f = plane_flow(p_, s[0], s[2], mu, known.d);
        else
          f = plane_flow(p_, s[sf.a], s[sf.b], mu, c, f.sigma);
        e.F = f.phi1;
        e.M = {0, 0, 0};
        e.M[sf.a] = f.M_a;
        e.M[sf.b] = f.M_b;
      } else {
        capv = cap(p_, s, eta, true, true);
        e = {capv.phi2, capv.M2};
      }
      flows[j] = e.M;
      if (!std::isfinite(e.F)) bad = true;
      r[3 + j] = std::isfinite(e.F) ? e.F / S : 1.0;
      const double dg = y[3 + j];
      for (int i = 0; i < 3; ++i) flow[static_cast<std::size_t>(i)] += dg * e.M[static_cast<std::size_t>(i)];
      if (!sf.is_cap) dg1 += dg;
      trflow += dg * (e.M[0] + e.M[1] + e.M[2]);
    }
    const double trf = flow[0] + flow[1] + flow[2];
    for (int i = 0; i < 3; ++i)  // s = s_trial - C : (sum dgamma M)
      r[i] = (s[static_cast<std::size_t>(i)] - trial[static_cast<std::size_t>(i)] + mod.lambda * trf +
              2.0 * mod.G * flow[static_cast<std::size_t>(i)]) /
             S;
    hardening = friction_hardening(p_, mu, eta);
    r[3 + k] = mu - mu_n - dg1 * hardening;   // eqs. 9-10, implicit
    r[4 + k] = y[4 + k] - ln_eta_n + trflow;  // eq. 25, implicit
    return r;
  };
  // The analytic Jacobian of the residual at y (its last evaluation).
  auto jacobian = [&](const Vector& y, Matrix& Jm) {
    const double mu = y[3 + k], eta = last_eta;
    const double dc_dlneta = eta * cohesion_slope(p_, eta);
    const auto [dh_dmu, dh_deta] = friction_hardening_slopes(p_, mu, eta);
    Jm.setZero();
    double dg1 = 0;
    // dflow/ds_c (3x3) and dflow/dmu, summed over the planes with their multipliers.
    // dflow/d ln eta (the cap's flow depends on eta through p_c).
    Eigen::Matrix3d dF = Eigen::Matrix3d::Zero();
    Eigen::Vector3d dFmu = Eigen::Vector3d::Zero(), dFeta = Eigen::Vector3d::Zero();
    for (int j = 0; j < k; ++j) {
      const Surface& sf = cand.surfaces[static_cast<std::size_t>(j)];
      const double dg = y[3 + j];
      const Arr3& M = flows[static_cast<std::size_t>(j)];
      const double tr = M[0] + M[1] + M[2];
      for (int i = 0; i < 3; ++i) Jm(i, 3 + j) = (mod.lambda * tr + 2.0 * mod.G * M[static_cast<std::size_t>(i)]) / S;
      Jm(4 + k, 3 + j) = tr;
      if (sf.is_cap) {  // yield row phi2/S; no friction flow
        for (int i = 0; i < 3; ++i) {
          Jm(3 + j, i) = capv.M2[static_cast<std::size_t>(i)];
          for (int c2 = 0; c2 < 3; ++c2)
            dF(i, c2) += dg * capv.dM2_ds[static_cast<std::size_t>(i)][static_cast<std::size_t>(c2)];
          dFeta[i] += dg * capv.dM2_deta[static_cast<std::size_t>(i)] * eta;
        }
        Jm(3 + j, 4 + k) = capv.dphi2_deta * eta / S;
        continue;
      }
      const PlaneFlow& f = planes[static_cast<std::size_t>(j)];
      dg1 += dg;
      dF(sf.a, sf.a) += dg * f.dMa_da;
      dF(sf.a, sf.b) += dg * f.dMa_db;
      dF(sf.b, sf.a) += dg * f.dMb_da;
      dF(sf.b, sf.b) += dg * f.dMb_db;
      dFmu[sf.a] += dg * f.dMa_dmu;
      dFmu[sf.b] += dg * f.dMb_dmu;
      // yield rows: r = phi1/S
      Jm(3 + j, sf.a) = f.dphi_da;
      Jm(3 + j, sf.b) = f.dphi_db;
      Jm(3 + j, 3 + k) = f.dphi_dmu / S;
      Jm(3 + j, 4 + k) = -dc_dlneta / S;
      Jm(3 + k, 3 + j) = -hardening;
    }
    const Eigen::RowVector3d trace_ds = dF.colwise().sum();  // d tr(flow)/d s_c
    for (int i = 0; i < 3; ++i) {
      for (int c2 = 0; c2 < 3; ++c2)
        Jm(i, c2) = (i == c2 ? 1.0 : 0.0) + mod.lambda * trace_ds[c2] + 2.0 * mod.G * dF(i, c2);
      Jm(i, 3 + k) = (mod.lambda * dFmu.sum() + 2.0 * mod.G * dFmu[i]) / S;
      Jm(i, 4 + k) = (mod.lambda * dFeta.sum() + 2.0 * mod.G * dFeta[i]) / S;
    }
    Jm(3 + k, 3 + k) = 1.0 - dg1 * dh_dmu;
    Jm(3 + k, 4 + k) = -dg1 * dh_deta * eta;
    for (int c2 = 0; c2 < 3; ++c2) Jm(4 + k, c2) = S * trace_ds[c2];
    Jm(4 + k, 3 + k) = dFmu.sum();
    Jm(4 + k, 4 + k) = 1.0 + dFeta.sum();
  };
  auto inf_norm = [](const Vector& v) { return v.cwiseAbs().maxCoeff(); };
  Vector r = residual(x);
  bool converged = false;
  Matrix J;
  for (int it = 0; it < 30 && !bad; ++it) {
    if (inf_norm(r) < 1e-12) {
      converged = true;
      break;
    }
    // Newton from the trial converges in a few iterations when the set has a solution; a set
    // still far from one after 12 has none near (measured: the failing tries of the plate
    // impact spent ~200 residual evaluations each).
    if (it == 12 && inf_norm(r) > 1e-6) break;
    jacobian(x, J);
    const Vector dx = lu_solve<n>(J, -r);
    double step = 1.0;
    Vector xn = x + dx, rn = residual(xn);
    for (int ls = 0; ls < 8 && inf_norm(rn) > inf_norm(r); ++ls) {
      step *= 0.5;
      xn = x + step * dx;
      rn = residual(xn);
    }
    // No descent along Newton's direction even at 1/256 of the step: this set has no solution
    // near here (another set will); stop rather than iterate on.
    if (!(inf_norm(rn) < inf_norm(r))) break;
    x = xn;
    r = rn;
  }
  if (!converged || bad) return std::nullopt;
  AnandGu::Return out{{x[0] * S, x[1] * S, x[2] * S}, x[3 + k], std::exp(x[4 + k]), 0.0, 0.0, cand.active};
  bool cap_active = false;
  double dgamma_min = 0.0;
  std::optional<double> main_phi1;  // of the last residual, at x
  for (int j = 0; j < k; ++j) {
    const Surface& sf = cand.surfaces[static_cast<std::size_t>(j)];
    cap_active = cap_active || sf.is_cap;
    if (!sf.is_cap && sf.a == 0 && sf.b == 2) main_phi1 = planes[static_cast<std::size_t>(j)].phi1;
    dgamma_min = std::min(dgamma_min, x[3 + j]);
    (sf.is_cap ? out.dgamma2 : out.dgamma1) += x[3 + j];
  }
  if (!admissible(p_, out, dgamma_min, cap_active, S, scope, main_phi1)) return std::nullopt;
  return out;
}

/// One active set: the cap alone (cap_return) or K = 1..3 surfaces (solve_set).
/// `known`: the main plane's solution at the trial if update() has it.
std::optional<AnandGu::Return> try_set(const StepParams& p, const Moduli& mod, const Arr3& trial, double mu_n,
                                       double eta_n, const Candidate& cand, Scope scope, const KnownPlane& known = {}) {
  if (cand.active == AnandGu::cap) return cap_return(p, mod, trial, mu_n, eta_n, scope);
  switch (cand.surfaces.size()) {
    case 1:
      return solve_set<1>(p, mod, trial, mu_n, eta_n, cand, scope, known);
    case 2:
      return solve_set<2>(p, mod, trial, mu_n, eta_n, cand, scope, known);
    default:
      return solve_set<3>(p, mod, trial, mu_n, eta_n, cand, scope, known);
  }
}

/// The least total slip sum(dgamma) >= 0 of the three planes (1,3), (1,2), (2,3) whose flows
/// remove the deviator `dev` (2G sum dgamma dev(M) = dev) at the apex, where the equal principal
/// stresses give every plane the same flow pair (M_a, M_b) (plane_flow). Two equations (the
/// deviator's first and third components), three non-negative unknowns: a linear programme,
/// whose optimum is at a vertex with at most two planes slipping. None: no such combination.
std::optional<double> apex_slip(double M_a, double M_b, const Arr3& dev, double two_G) {
  constexpr std::array<Surface, 3> planes{kP13, kP12, kP23};
  std::array<Arr3, 3> d{};  // dev(M) of each plane
  const double mean = (M_a + M_b) / 3.0;
  for (std::size_t j = 0; j < 3; ++j) {
    d[j] = {-mean, -mean, -mean};
    d[j][static_cast<std::size_t>(planes[j].a)] += M_a;
    d[j][static_cast<std::size_t>(planes[j].b)] += M_b;
  }
  const double t0 = dev[0] / two_G, t2 = dev[2] / two_G, scale = std::abs(t0) + std::abs(t2);
  if (!(scale > 0)) return 0.0;
  std::optional<double> best;
  for (std::size_t j = 0; j < 3; ++j)
    for (std::size_t k = j + 1; k < 3; ++k) {
      const double det = d[j][0] * d[k][2] - d[k][0] * d[j][2];
      if (!(std::abs(det) > 1e-12)) continue;
      const double x = (t0 * d[k][2] - d[k][0] * t2) / det, y = (d[j][0] * t2 - t0 * d[j][2]) / det;
      if (x < -1e-12 * scale || y < -1e-12 * scale) continue;
      const double sum = std::max(x, 0.0) + std::max(y, 0.0);
      if (!best || sum < *best) best = sum;
    }
  return best;
}

/// mu of eqs. 9-10 after a slip `slip` at eta, implicit: the root of
/// g(mu) = mu - mu_n - slip h(mu, eta), which lies between mu_n and mu_s(eta). g rises with mu
/// (h falls with it: g' = 1 + slip h_mu p |x|^(p-1) / mu_s, x = 1 - mu/mu_s) and, for p >= 1,
/// is concave below mu_s and convex above it, so Newton from mu_n approaches the root from
/// mu_n's side without passing it; the bracket catches round-off and p < 1. A few iterations
/// (one pow each) instead of the ~55 of a bisection to 1e-16: the apex return calls this in
/// its fixed-point loop, and the bisection was a fifth of the SiC cylinder's step once its
/// powder unloads to the tension cut-off (tools/bench cylinder).
double hardened_friction(const StepParams& p, double mu_n, double slip, double eta) {
  if (!(slip > 0) || p.h_mu == 0) return mu_n;
  const double ms = saturation_friction(p, eta);
  double lo = std::min(mu_n, ms), hi = std::max(mu_n, ms), mu = mu_n;
  for (int it = 0; it < 100; ++it) {
    const double x = 1.0 - mu / ms, ax = std::abs(x);
    const double t = std::pow(ax, p.p_exp - 1.0);  // |x|^(p-1); h = h_mu t |x| sgn(x), eq. 10
    const double g = mu - mu_n - slip * p.h_mu * (ax > 0 ? t * x : 0.0);
    if (g == 0.0) return mu;
    (g > 0 ? hi : lo) = mu;
    const double slope = 1.0 + slip * p.h_mu * p.p_exp * t / ms;
    double next = mu - g / slope;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - mu) <= 1e-16 * std::abs(mu) || hi - lo <= 1e-16 * hi) return next;
    mu = next;
  }
  return mu;
}

/// The apex of the distortion cone, the tension limit of eq. 26: s1 = s2 = s3 = A = -p0(mu,
/// c(eta)). The planes' flows (eqs. 12-14) remove the trial's deviator with the least total
/// slip (apex_slip); mu hardens with that slip (eqs. 9-10, implicit) and so moves the apex;
/// eta follows the whole plastic volume change (mean_trial - A)/K (eq. 25). Beyond the tension
/// limit (a dilation) the cut-off sets that change: it takes what the planes' flow does not
/// give, and caps what a dilatant flow would give beyond it (a SiC trial of the 25 um cylinder,
/// all three stresses tensile, needs the cap: requiring the cut-off's share to be >= 0 there
/// left it without a return). Below the limit the apex compacts, which only a contractive flow
/// (beta < 0, mu < mu_cv) can do, and by at least that much.
std::optional<AnandGu::Return> apex_return(const StepParams& p_, const Moduli& mod, const Arr3& trial, double mu_n,
                                           double eta_n, Scope scope) {
  const double ftol = 1e-9 * stress_scale(p_, trial);
  const double mean_trial = (trial[0] + trial[1] + trial[2]) / 3.0;
  Arr3 dev{trial[0] - mean_trial, trial[1] - mean_trial, trial[2] - mean_trial};
  // A hydrostatic trial's deviator is round-off ((3a)/3 need not be a): a uniform remainder that
  // no plane flow (deviatoric) can remove. Within a few ulps of the trial it is zero.
  const double ulp = 8.0 * std::numeric_limits<double>::epsilon() *
                     std::max({std::abs(trial[0]), std::abs(trial[1]), std::abs(trial[2])});
  if (std::abs(dev[0]) <= ulp && std::abs(dev[1]) <= ulp && std::abs(dev[2]) <= ulp) dev = {0.0, 0.0, 0.0};
  double mu = mu_n, eta = eta_n, apex_mean = 0, slip = 0, plane_volume = 0;
  bool converged = false;
  for (int it = 0; it < 100 && !converged; ++it) {
    const double c = cohesion(p_, eta);
    apex_mean = -tension_limit(p_, mu, c);
    const PlaneFlow f = plane_flow(p_, apex_mean, apex_mean, mu, c);
    const auto g = apex_slip(f.M_a, f.M_b, dev, 2.0 * mod.G);
    if (!g) return std::nullopt;
    slip = *g;
    plane_volume = slip * (f.M_a + f.M_b);
    const double eta_next = eta_n * std::exp(-(mean_trial - apex_mean) / mod.K);
    const double mu_next = hardened_friction(p_, mu_n, slip, eta_next);
    converged = std::abs(mu_next - mu) <= 1e-15 * std::max(1.0, mu) && std::abs(eta_next - eta) <= 1e-15;
    mu = mu_next;
    eta = eta_next;
  }
  if (!converged) return std::nullopt;
  apex_mean = -tension_limit(p_, mu, cohesion(p_, eta));
  const double volume = (mean_trial - apex_mean) / mod.K, vtol = ftol / mod.K;
  if (volume < -vtol && plane_volume > volume + vtol) return std::nullopt;
  const Arr3 s{apex_mean, apex_mean, apex_mean};
  if (!(eta > 0 && eta < 1) || !admissible_F(all_F(p_, s, mu, eta, ftol), scope, ftol)) return std::nullopt;
  return AnandGu::Return{s, mu, eta, slip, 0.0, AnandGu::apex};
}

/// No single active set is admissible: at the cone-cap corner the non-associated, dilatant
/// distortion flow can need a negative multiplier in the joint return (the consistency problem
/// then has no admissible solution). The operator split of the two mechanisms: alternate the
/// distortion return (planes, edges or apex) and the cap return, each with non-negative
/// multipliers, until the state satisfies both; reported as `cap_cone_split`, never silent.
std::optional<AnandGu::Return> split_return(const StepParams& p_, const Moduli& mod, const Arr3& trial, double mu_n,
                                            double eta_n) {
  using Return = AnandGu::Return;
  const double ftol = 1e-9 * stress_scale(p_, trial);
  Return cur{trial, mu_n, eta_n, 0.0, 0.0, AnandGu::cap_cone_split};
  for (int it = 0; it < 200; ++it) {
    const auto F = all_F(p_, cur.s, cur.mu, cur.eta, ftol);
    const double top = -tension_limit(p_, cur.mu, cohesion(p_, cur.eta));
    const bool cone_ok = admissible_F(F, Scope::cone, ftol) && (cur.s[0] + cur.s[1] + cur.s[2]) / 3.0 <= top + ftol;
    const bool cap_ok = admissible_F(F, Scope::cap, ftol);
    if (cone_ok && cap_ok) return cur;
    if (!cone_ok) {
      std::optional<Return> r;
      for (const auto& cand : candidates())
        if (!r && (cand.active == AnandGu::main_plane || cand.active == AnandGu::upper_edge ||
                   cand.active == AnandGu::lower_edge))
          r = try_set(p_, mod, cur.s, cur.mu, cur.eta, cand, Scope::cone);
      if (!r) r = apex_return(p_, mod, cur.s, cur.mu, cur.eta, Scope::cone);
      if (!r) break;
      cur = {r->s, r->mu, r->eta, cur.dgamma1 + r->dgamma1, cur.dgamma2, AnandGu::cap_cone_split};
    }
    if (!admissible_F(all_F(p_, cur.s, cur.mu, cur.eta, ftol), Scope::cap, ftol)) {
      const auto r = try_set(p_, mod, cur.s, cur.mu, cur.eta, candidates()[1], Scope::cap);
      if (!r) break;
      cur = {r->s, r->mu, r->eta, cur.dgamma1, cur.dgamma2 + r->dgamma2, AnandGu::cap_cone_split};
    }
  }
  return std::nullopt;
}

/// return_map with the moduli at eta_n given (update() has them from the trial, and perhaps the
/// main plane's solution there: `known`); nullopt when no active set admits a return.
std::optional<AnandGu::Return> return_with(const StepParams& p_, const Moduli& mod, const Arr3& trial, double mu_n,
                                           double eta_n, int hint, const KnownPlane& known = {}) {
  using enum AnandGu::Active;
  // The last step's set first (loading paths keep their set for many steps): any admissible set
  // is a solution, so the order only saves work; then the fixed order. A point that needed the
  // split last step (below) tries the cap alone and then the split: at the cone-cap corner the
  // joint sets keep failing there, and trying all seven each step cost most of the plate-impact run.
  if (hint == apex)  // a point at the tension cut-off tends to stay there
    if (auto r = apex_return(p_, mod, trial, mu_n, eta_n, Scope::all)) return *r;
  if (hint == cap_cone_split) {
    if (auto r = try_set(p_, mod, trial, mu_n, eta_n, candidates()[1], Scope::all)) return *r;
    if (auto r = split_return(p_, mod, trial, mu_n, eta_n)) return *r;
  }
  for (const auto& cand : candidates())
    if (cand.active == hint)
      if (auto r = try_set(p_, mod, trial, mu_n, eta_n, cand, Scope::all, known)) return *r;
  for (const auto& cand : candidates())
    if (cand.active != hint)
      if (auto r = try_set(p_, mod, trial, mu_n, eta_n, cand, Scope::all, known)) return *r;
  if (auto r = apex_return(p_, mod, trial, mu_n, eta_n, Scope::all)) return *r;
  if (auto r = split_return(p_, mod, trial, mu_n, eta_n)) return *r;
  return std::nullopt;
}

std::string no_return_message(const Arr3& trial, double mu_n, double eta_n) {
  std::ostringstream m;
  m.precision(17);
  m << "Anand-Gu return mapping found no admissible active set for trial principal stresses (" << trial[0] << ", "
    << trial[1] << ", " << trial[2] << ") Pa, mu = " << mu_n << ", eta = " << eta_n;
  return m.str();
}

/// The elastic trial of a step (eq. 1) with the moduli at eta_n (eq. 3), and its principal values
/// and directions (s1 >= s2 >= s3).
struct Trial {
  Moduli mod;
  Mat3 stress;
  Principal pt;
};
Trial elastic_trial_of(const StepParams& p_, const AnandGu::State& s0, const Mat3& D, const Mat3& W, double dt) {
  const auto mod = elastic_moduli(p_, s0.eta);
  const Mat3 rotated = rotate_hughes_winget(s0.stress, W, dt);
  const Mat3 trial = rotated + dt * (mod.lambda * D.trace() * Mat3::Identity() + 2.0 * mod.G * D);  // eq. 1
  return {mod, trial, principal(trial)};
}

}  // namespace

AnandGu::Return AnandGu::return_map(const Arr3& trial, double mu_n, double eta_n, int hint) const {
  // The local law's return (no internal-length term: the test API takes no state).
  if (auto r = return_with(StepParams{p_}, elastic_moduli(p_, eta_n), trial, mu_n, eta_n, hint)) return *r;
  throw NumericalError(no_return_message(trial, mu_n, eta_n));
}

std::string AnandGu::failure_message(const State& s0, const Mat3& D, const Mat3& W, double dt) const {
  return no_return_message(elastic_trial_of(step_params(s0), s0, D, W, dt).pt.values, s0.mu, s0.eta);
}

StepParams AnandGu::step_params(const State& s) const {
  StepParams q{p_};
  if (p_.gradient_modulus > 0 && s.gamma1_excess != 0.0) {
    const double c = cohesion(p_, s.eta);
    q.cohesion_shift = std::clamp(p_.gradient_modulus * s.gamma1_excess, -c, 0.9 * p_.s_star - c);
  }
  return q;
}

Update<AnandGu::State> AnandGu::update(const State& s0, const Mat3& D, const Mat3& W, double dt) const {
  return update_with(step_params(s0), s0, D, W, dt);
}

Update<AnandGu::State> AnandGu::update_with(const StepParams& p, const State& s0, const Mat3& D, const Mat3& W,
                                            double dt) const {
  State s = s0;
  const Trial tr = elastic_trial_of(p, s0, D, W, dt);
  const auto& mod = tr.mod;
  const Mat3& trial = tr.stress;
  const Principal& pt = tr.pt;  // s1 >= s2 >= s3
  const Arr3& ts = pt.values;
  const Mat3& V = pt.vectors;
  const auto c = cohesion(p, s0.eta);
  const double S = stress_scale(p, ts);
  // Elastic if the trial satisfies the cap, the tension limit and the distortion surface (the
  // cheap tests first: the distortion needs an inner Newton solve).
  const double f2 = anand_gu::cap(p, ts, s0.eta).phi2;
  KnownPlane known;
  const bool elastic_trial = (!std::isfinite(f2) || f2 <= 1e-9 * S) &&
                             (ts[0] + ts[1] + ts[2]) / 3.0 <= -tension_limit(p, s0.mu, c) &&
                             phi1_for_test(p, ts, s0.mu, c, 1e-9 * S, &known) <= 1e-9 * S;
  const Mat3 trial_sym = 0.5 * (trial + trial.transpose());
  // The rate-independent return (Tbar, qbar) of the trial; an elastic trial is its own return.
  const std::optional<Return> returned =
      elastic_trial ? std::optional<Return>(Return{ts, s0.mu, s0.eta, 0.0, 0.0, elastic})
                    : return_with(p, mod, ts, s0.mu, s0.eta, static_cast<int>(s0.active), known);
  if (!returned) return {s0, Status::failed};
  const Return& ret = *returned;
  const Mat3 Tbar =
      elastic_trial ? trial_sym : Mat3(V * Eigen::Vector3d(ret.s[0], ret.s[1], ret.s[2]).asDiagonal() * V.transpose());
  // Duvaut-Lions (eqs. 27-29) by backward Euler (Simo & Hughes 1998, Sect. 2.7; the paper's
  // exponential eq. 28 is inconsistent between its limits, see cases/materials/README.md "Rate dependence"):
  //   T = (T_trial + (dt/T_R) Tbar) / (1 + dt/T_R),   q = (q_n + (dt/T_R) qbar) / (1 + dt/T_R),
  // i.e. T = T_trial + w (Tbar - T_trial) and q = q_n + w (qbar - q_n) with w = dt/(dt + T_R):
  // the stress takes the share w of the return's plastic correction and the internal variables
  // the same share of its plastic strain (ln eta: the plastic volume; the multipliers; mu), so
  // they stay consistent. w = 1 at T_R = 0 (rate independent), w -> 0 as T_R -> inf (elastic).
  const double w = dt / (dt + p.relaxation_time);
  s.stress = trial_sym + w * (Tbar - trial_sym);
  s.mu = s0.mu + w * (ret.mu - s0.mu);
  s.eta = s0.eta * std::exp(w * std::log(ret.eta / s0.eta));
  s.gamma1 = s0.gamma1 + w * ret.dgamma1;
  s.gamma2 = s0.gamma2 + w * ret.dgamma2;
  s.active = ret.active;
  s.plastic_volume = std::log(eta0_ / s.eta);
  return {s};
}

void AnandGu::derive(State& s) const {
  const Arr3 fs = principal_values(s.stress);
  const StepParams q = step_params(s);
  s.phi1 = distortion(q, fs, s.mu, cohesion(q, s.eta), Corner::none).phi1;
  s.phi2 = anand_gu::cap(q, fs, s.eta).phi2;
}

namespace {
double p_wave_modulus(const Moduli& m) { return m.K + 4.0 * m.G / 3.0; }  // K + 4G/3, eq. 3's moduli
}  // namespace

double AnandGu::bulk_sound_speed(const State& s, double rho) const {
  return std::sqrt(elastic_moduli(p_, s.eta).K / rho);
}

double AnandGu::wave_speed(const State& s, double rho) const {
  return std::sqrt(p_wave_modulus(elastic_moduli(p_, s.eta)) / rho);
}

double AnandGu::contact_modulus(const State& s) const { return p_wave_modulus(elastic_moduli(p_, s.eta)); }

AnandGu::ElasticTerms AnandGu::elastic_terms(const State& s, double rho) const {
  const auto m = elastic_moduli(p_, s.eta);
  return {std::sqrt(m.K / rho), std::sqrt(p_wave_modulus(m) / rho), p_wave_modulus(m)};
}

double AnandGu::stored_energy(const State& s) const {
  const auto m = elastic_moduli(p_, s.eta);
  const double pr = pressure(s.stress);
  const Mat3 Sd = deviator(s.stress);
  return pr * pr / (2.0 * m.K) + ddot(Sd, Sd) / (4.0 * m.G);
}

}  // namespace gransph::materials
