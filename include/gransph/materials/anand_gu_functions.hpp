#pragma once
// The pieces of the Anand-Gu two-mechanism granular model of Gailly & Espinosa (2001),
// Section 2, with the paper's misprints read as documented in cases/materials/README.md:
// density-dependent elasticity, cohesion, friction saturation and hardening, dilatancy, the
// consolidation cap, the tension limit, and the two yield functions with their flow tensors in
// the principal frame. Pure functions of validated parameters; the return mapping (anand_gu.hpp)
// builds on them. Stresses tension positive, Pa.
#include <array>
#include <cmath>
#include <limits>
#include <string_view>

#include "gransph/materials/parameters.hpp"

namespace gransph::materials::anand_gu {

struct Params {
  double solid_density = 3970.0;            ///< rho_s, kg/m^3 (Table 3 "initial density")
  double dense_youngs_modulus = 374e9;      ///< E at eta = 1, Pa (Table 3, fully dense reading)
  double dense_poisson_ratio = 0.22;        ///< nu at eta = 1 (Table 3)
  double e2 = 3.6619;                       ///< E = E1 exp(E2 eta), eq. 3
  double nu2 = 0.18149;                     ///< nu = nu1 exp(-nu2 eta), eq. 3
  double cap_b = 500e6;                     ///< B, Pa, eq. 23
  double cap_n = 5.0;                       ///< n, eq. 23
  double eta_m = 0.3;                       ///< eta_m, eqs. 8 and 23
  double cap_shape = 0.6;                   ///< M, eq. 22
  double cohesion_a = 10e6;                 ///< A, Pa, eq. 8 (not in Table 3: c(1) = 10 MPa, Section 3.1.2)
  double cohesion_m = 3.0;                  ///< m, eq. 8
  double s_star = 500e6;                    ///< s*, Pa, eq. 4 (Section 3.1.2)
  double h_mu = 300.0;                      ///< h_mu, eq. 10
  double p_exp = 1.88;                      ///< p, eq. 10
  double mu_cv = 0.05;                      ///< mu_cv, eq. 11 (Table 3; disputed: cases/materials/README.md)
  double b = 0.071;                         ///< b, eq. 11
  double q = 1.0;                           ///< q, eq. 11
  double eta_cr = 0.3;                      ///< eta_cr, eq. 11
  double h_beta = 2.5;                      ///< h_beta, eq. 14
  double mu0 = 0.05;                        ///< mu(0), eq. 9 (not in the paper; cases state it)
  double relaxation_time = 1e-13;           ///< T_R, s, eqs. 27-29
  double initial_relative_density = 0.378;  ///< eta0, eq. 25 (the bodies start at rho_s eta0)
  // The internal length (not in the paper; cases/materials/README.md "Internal length"): the
  // distortion's strength carries g e, with e = gamma1 - gamma1_bar, gamma1_bar the average of
  // gamma1 over a disc of radius R (the integral form of gradient plasticity), or e = -l^2
  // laplacian(gamma1) (its gradient form). All 0: the paper's local law.
  double nonlocal_length = 0.0;   ///< R, m: the radius of the weight (1 - r^2/R^2)^2 of gamma1_bar
  double gradient_length = 0.0;   ///< l, m: the gradient form's length
  double gradient_modulus = 0.0;  ///< g, Pa: the strength per unit of the excess e
};

/// The parameters of one particle's step: the law's and the internal length's strength term
/// g (gamma1 - gamma1_bar) of that particle, Pa (AnandGu::step_params; 0 in the local law),
/// which cohesion() of a StepParams adds. Not case keys: Params holds those alone.
struct StepParams : Params {
  double cohesion_shift = 0.0;
};

/// The case-file keys of an anand_gu material (all required), in the order they are read and
/// checked.
inline constexpr std::array<materials::Parameter<Params>, 25> kParameters{{
    {"solid_density", &Params::solid_density, "kg/m^3", above(0), "rho_s, the density of the solid grains (Table 3)"},
    {"dense_youngs_modulus", &Params::dense_youngs_modulus, "Pa", above(0),
     "E(1), Young's modulus at full density (eq. 3)"},
    {"dense_poisson_ratio", &Params::dense_poisson_ratio, "1", between(-1, Bound::open, 0.5, Bound::open),
     "nu(1), Poisson's ratio at full density (eq. 3)"},
    // Priors (the discovery workflow's look-alike test): E(eta0)/E(1) = exp(-E2 (1 - eta0)) for the
    // shipped eta0 = 0.378 runs from 54% (E2 = 1) to 0.7% (E2 = 8): a 38%-dense compact with more
    // than half the dense modulus, or less than a hundredth of it, is not a powder of this kind.
    {"e2",
     &Params::e2,
     "1",
     at_least(0),
     "E2 of E = E1 exp(E2 eta) (eq. 3)",
     Need::required,
     {between(1, Bound::closed, 8, Bound::closed), true}},
    // nu(0) = nu(1) exp(nu2) <= 0.35 for nu2 <= 0.45 (loose powders' Poisson's ratios lie near 0.2-0.3).
    {"nu2",
     &Params::nu2,
     "1",
     at_least(0),
     "nu2 of nu = nu1 exp(-nu2 eta) (eq. 3)",
     Need::required,
     {between(0, Bound::closed, 0.45, Bound::closed), true}},
    {"cap_b", &Params::cap_b, "Pa", above(0), "B, the scale of the cap pressure p_c(eta) (eq. 23)"},
    {"cap_n",
     &Params::cap_n,
     "1",
     at_least(0),
     "n, the exponent of eta in p_c(eta) (eq. 23)",
     Need::required,
     {between(1, Bound::closed, 10, Bound::closed), true}},
    {"eta_m", &Params::eta_m, "1", between(0, Bound::closed, 1, Bound::open),
     "eta_m, the density below which cohesion and cap pressure vanish (eqs. 8 and 23)"},
    {"cap_shape", &Params::cap_shape, "1", above(0), "M, the cap's aspect ratio (eq. 22)"},
    // c(1) = 10 MPa of Section 3.1.2; 1-100 MPa spans green compacts to sintered ceramics' cohesion.
    {"cohesion_a",
     &Params::cohesion_a,
     "Pa",
     at_least(0),
     "A, the cohesion at full density (eq. 8)",
     Need::required,
     {between(1e6, Bound::closed, 100e6, Bound::closed), true}},
    {"cohesion_m", &Params::cohesion_m, "1", at_least(0), "m, the exponent of eta in c(eta) (eq. 8)"},
    {"s_star", &Params::s_star, "Pa", above(0), "s*, the saturation of the shear strength s(sigma) (eq. 4)"},
    // A decade either side of Table 3's 300: friction saturating over plastic shear strains of 0.3% to 30%.
    {"h_mu",
     &Params::h_mu,
     "1",
     at_least(0),
     "h_mu, the rate of friction hardening h(mu) (eq. 10)",
     Need::required,
     {between(30, Bound::closed, 3000, Bound::closed), true}},
    {"p_exp", &Params::p_exp, "1", above(0), "p, the exponent of h(mu) (eq. 10)"},
    {"mu_cv", &Params::mu_cv, "1", above(0), "mu_cv, the friction at constant volume (eqs. 11 and 14)"},
    {"b", &Params::b, "1", at_least(0), "b, the density term of the saturation friction mu_s(eta) (eq. 11)"},
    {"q", &Params::q, "1", above(0), "q, the exponent of mu_s(eta) (eq. 11)"},
    {"eta_cr", &Params::eta_cr, "1", between(0, Bound::closed, 1, Bound::open),
     "eta_cr, the density above which mu_s rises (eq. 11)"},
    // beta = h_beta (mu - mu_cv) of 0.05-0.5 per unit of (mu - mu_cv) = 0.1: Table 3's 2.5 within a factor 5.
    {"h_beta",
     &Params::h_beta,
     "1",
     at_least(0),
     "h_beta, the dilatancy beta = h_beta (mu - mu_cv) (eq. 14)",
     Need::required,
     {between(0.5, Bound::closed, 5, Bound::closed), true}},
    {"mu0", &Params::mu0, "1", above(0), "mu(0), the initial friction (eq. 9)"},
    // Not calibrated (the paper gives no T_R; the default 1e-13 s is rate independence); 1 ps - 0.1 us
    // brackets the relaxation times of shock-loaded ceramics and powders.
    {"relaxation_time",
     &Params::relaxation_time,
     "s",
     at_least(0),
     "T_R, the Duvaut-Lions relaxation time (eqs. 27-29)",
     Need::required,
     {between(1e-12, Bound::closed, 1e-7, Bound::closed), false}},
    {"initial_relative_density", &Params::initial_relative_density, "1", between(0, Bound::open, 1, Bound::open),
     "eta0, the relative density the bodies start at (eq. 25)"},
    {"nonlocal_length", &Params::nonlocal_length, "m", at_least(0),
     "R, the radius of the nonlocal average gamma1_bar of gamma1 (internal length; 0: local)", Need::optional},
    {"gradient_length", &Params::gradient_length, "m", at_least(0),
     "l, the length of the gradient form -l^2 laplacian(gamma1) (internal length; 0: local)", Need::optional},
    {"gradient_modulus", &Params::gradient_modulus, "Pa", at_least(0),
     "g, the distortion strength per unit of the excess (internal length; 0: local)", Need::optional},
}};

/// The constraints between the keys, checked after their ranges.
inline constexpr std::array<materials::Relation<Params>, 4> kRelations{{
    // c(eta) <= c(1) = A must stay below s*: the tension limit atanh(c/s*) needs c < s*.
    {"cohesion_a", &Params::cohesion_a, [](const Params& p) { return p.cohesion_a < p.s_star; },
     "< s_star (the tension limit needs c < s*)"},
    // nu must stay in (-1, 0.5) for every eta in [0, 1].
    {"nu2", &Params::nu2, [](const Params& p) { return p.dense_poisson_ratio * std::exp(p.nu2) < 0.5; },
     "small enough that nu(0) = nu_dense exp(nu2) < 0.5"},
    // The internal length needs a modulus and one length: a length without a modulus, or a modulus
    // without a length, would silently be the local law.
    {"gradient_modulus", &Params::gradient_modulus,
     [](const Params& p) { return (p.gradient_modulus > 0) == (p.nonlocal_length > 0 || p.gradient_length > 0); },
     "> 0 exactly when nonlocal_length or gradient_length > 0 (give a modulus with a length, or neither)"},
    {"gradient_length", &Params::gradient_length,
     [](const Params& p) { return !(p.gradient_length > 0 && p.nonlocal_length > 0); },
     "> 0 only when nonlocal_length = 0 (the integral form or the gradient form, not both)"},
}};

/// Throws std::invalid_argument naming the first parameter out of its range.
void validate(const Params& p);

struct Moduli {
  double E, nu, K, G, lambda;
};
/// eq. 3, fully dense reading: E = E1 exp(E2 eta), nu = nu1 exp(-nu2 eta) with E(1), nu(1) the
/// dense values.
Moduli elastic_moduli(const Params& p, double eta);

double cohesion(const Params& p, double eta);  ///< c(eta), eq. 8, Pa
/// c(eta) plus the step's internal-length term p.cohesion_shift, Pa: what the return mapping uses.
inline double cohesion(const StepParams& p, double eta) {
  return cohesion(static_cast<const Params&>(p), eta) + p.cohesion_shift;
}
double cap_pressure(const Params& p, double eta);                   ///< p_c(eta), eq. 23, Pa
double cap_pressure_slope(const Params& p, double eta);             ///< d p_c / d eta, eq. 23, Pa
double cap_pressure_log_slope(const Params& p, double eta);         ///< d ln p_c / d eta, eq. 23 (0 for eta <= eta_m)
double saturation_friction(const Params& p, double eta);            ///< mu_s(eta), eq. 11
double friction_hardening(const Params& p, double mu, double eta);  ///< h(mu), eq. 10
double dilatancy(const Params& p, double mu);                       ///< beta = h_beta (mu - mu_cv), eq. 14
double cohesion_slope(const Params& p, double eta);                 ///< dc/deta, eq. 8, Pa
/// dh/dmu and dh/deta of eq. 10 (with mu_s(eta) of eq. 11).
std::array<double, 2> friction_hardening_slopes(const Params& p, double mu, double eta);
/// tanh(x) and sech^2(x) = 1 - tanh^2(x) from one exp (glibc's tanh costs about three):
/// e = exp(-2|x|), tanh = sgn(x) (1 - e)/(1 + e), sech^2 = 4e/(1 + e)^2. Absolute error of a
/// few ulp of 1 (the relative error of tanh grows as 1e-16/|x| near 0, harmless where it is
/// multiplied by s* and added to stresses).
struct TanhSech2 {
  double t, sech2;
};
inline TanhSech2 tanh_sech2(double x) {
  const double e = std::exp(-2.0 * std::abs(x)), inv = 1.0 / (1.0 + e), t = (1.0 - e) * inv;
  return {x < 0 ? -t : t, 4.0 * e * inv * inv};
}
/// s(sigma) = c + s* tanh(mu sigma / s*), eq. 4; sigma the plane's normal stress, compression positive.
double shear_strength(const Params& p, double sigma, double mu, double c);
/// p0 = -(s*/mu) atanh(c/s*), eq. 26 with atanh for its printed tan^-1 (the root of s(sigma) = 0): the mean
/// stress is limited to -p0 in tension, where the distortion surface closes. Pa (<= 0).
double tension_limit(const Params& p, double mu, double c);

/// Which principal-stress case of eqs. 15-21 holds.
enum class Corner { none, lower_edge, upper_edge };  ///< (i) s1>s2>s3; (ii) s2 = s3; (iii) s1 = s2

/// The distortion mechanism on the critical plane (eqs. 4-7) for sorted principal stresses
/// s1 >= s2 >= s3: the plane's normal stress sigma (compression positive) solved from
/// sigma = -(s1+s3)/2 - (1/2) sin(phi) (s1 - s3), phi = atan(mu~(sigma)), mu~ = mu / cosh^2(mu sigma/s*);
/// tau = (1/2) cos(phi) (s1 - s3); phi1 = tau - s(sigma).
struct Distortion {
  double phi1, tau, sigma, mu_tilde;  ///< sigma: the critical plane's normal stress, compression positive
  double tanh_x, sech2_x;             ///< tanh and sech^2 of mu sigma / s* at the solution
  std::array<double, 3> P, N;         ///< flow tensors in the principal frame, eqs. 16-21 (trace-1 corners)
};
/// `start`: where Newton for sigma starts (the solution at a nearby stress); NaN: -(s1 + s3)/2.
Distortion distortion(const Params& p, const std::array<double, 3>& s, double mu, double c, Corner corner,
                      double start = std::numeric_limits<double>::quiet_NaN());

/// Whether sigma's equation in distortion(), g(sigma) = sigma + (s1+s3)/2 + (d/2) sin(phi) = 0,
/// d = s1 - s3, has a single root for every stress state with this d and mu: its slope
/// g' = 1 - (d/2) cos^3(phi) (2 mu^2/s*) sech^2(x) tanh(x) is >= 1 - d mu^2 (2/(3 sqrt 3))/s*
/// (sech^2 tanh <= 2/(3 sqrt 3), cos(phi) <= 1), > 0 when d mu^2 < 2.5 s* (2.5 < 3 sqrt(3)/2).
/// Then every start (cold or warm) converges to the same sigma, and so to the same phi1.
inline bool single_critical_plane(const Params& p, double d, double mu) { return d * mu * mu < 2.5 * p.s_star; }

/// An upper bound of distortion()'s phi1 without its Newton solve, for a test phi1 <= tol that
/// is usually far from tight. With every principal stress compressive (s1 <= 0) the planes of
/// the (1,3) circle have sigma in [-s1, -s3] >= 0, where s(sigma) is concave (mu > 0) and so lies
/// above its chord L; then phi1 = max (tau - s) <= max (tau - L) = R sqrt(1 + k^2) - L(C), C and R
/// the circle's centre and radius, k the chord's slope. +infinity where it does not apply.
double distortion_bound(const Params& p, const std::array<double, 3>& s, double mu, double c);

/// One distortion plane (a, b), s_a >= s_b, with the non-associated flow of eqs. 12-17 and the
/// derivatives a return map's Jacobian needs (case (i) forms; the planes of the edge sets use
/// the same forms on their own pair). With the envelope theorem on eqs. 4-7,
///   d phi1/d s_a = P_a + mu~ N_a,  d phi1/d s_b = P_b + mu~ N_b,  d phi1/d mu = -sigma sech^2(x),
///   d phi1/d c = -1 (x = mu sigma/s*),
/// and the flow M = V/|V|, V = P + beta N, through mu~(sigma(s_a, s_b, mu), mu), with d sigma
/// from implicit differentiation of sigma's equation (see distortion()).
struct PlaneFlow {
  double phi1;
  double sigma = std::numeric_limits<double>::quiet_NaN();  ///< the critical plane's normal stress
  double M_a, M_b;                                          ///< flow components on a and b
  double dphi_da, dphi_db, dphi_dmu;
  double dMa_da, dMa_db, dMa_dmu, dMb_da, dMb_db, dMb_dmu;
};
/// `start` as for distortion().
PlaneFlow plane_flow(const Params& p, double s_a, double s_b, double mu, double c,
                     double start = std::numeric_limits<double>::quiet_NaN());
/// The same from distortion()'s solution `d` of the plane (s_a, s_b) at this mu (and its c):
/// plane_flow(p, s_a, s_b, mu, c, start) is plane_flow(p, s_a, s_b, mu, distortion(p, {s_a, ., s_b},
/// mu, c, Corner::none, start)); for a caller that already has the solution.
PlaneFlow plane_flow(const Params& p, double s_a, double s_b, double mu, const Distortion& d);
/// The consolidation cap (eq. 22) with p-bar = -tr/3, tau-bar = sqrt(S:S/2): phi2 and its gradient
/// M2 = d phi2 / d sigma_i in the principal frame (associated flow, eq. 24). The mechanism exists
/// only for p-bar > p_c/2 (eq. 22); below, phi2 = -infinity and M2 = 0, unless `extended`: then
/// the pressure term is clipped at p_c/2 (phi2 = tau-bar/M - p_c/2), a continuous extension that
/// lets Newton iterates of the return cross p_c/2 (an accepted cap return has p-bar > p_c/2).
/// With the derivatives a return map's Jacobian needs (a = p-bar - p_c/2, b = tau-bar/M, R = |(a, b)|):
///   M2_i = (a A_i + b B_i)/R,  A_i = -1/3,  B_i = dev_i/(2 M tau-bar),
///   d M2_i/d s_j = (A_i A_j + B_i B_j + b dB_i/ds_j - M2_i M2_j)/R,
///   d M2_i/d eta = a'(A_i - M2_i a/R)/R,  d phi2/d eta = a a'/R - p_c'/2,  a' = -p_c'/2
/// (where a is clipped at 0 its derivatives are dropped; at tau-bar = 0 the B terms are).
struct Cap {
  double phi2, p_bar, tau_bar;
  std::array<double, 3> M2;
  // Filled only when cap() is asked for them (`derivatives`):
  std::array<std::array<double, 3>, 3> dM2_ds{};  ///< d M2_i / d s_j, 1/Pa
  std::array<double, 3> dM2_deta{};
  double dphi2_deta = 0.0;  ///< Pa
};
Cap cap(const Params& p, const std::array<double, 3>& s, double eta, bool extended = false, bool derivatives = false);

}  // namespace gransph::materials::anand_gu
