#pragma once
// von Mises (J2) plasticity with linear and/or power hardening, rate- and temperature-free, on
// the shared J2 return (j2_plasticity.hpp); pressure from the Mie-Grueneisen EOS or, without one,
// the linear bulk response p = K ln(rho/rho0).
#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string_view>

#include "gransph/core/types.hpp"
#include "gransph/materials/j2_plasticity.hpp"
#include "gransph/materials/mie_gruneisen.hpp"

namespace gransph::materials {

struct VonMises : J2Law<VonMises, J2Variables> {
  static constexpr std::string_view model = "von_mises";

  struct Params {
    double density = 7850.0;             ///< rho0, kg/m^3
    double youngs_modulus = 200e9;       ///< Pa
    double poisson_ratio = 0.29;         ///< -
    double yield_stress = 600e6;         ///< Y, the flow stress at eps_p = 0, Pa
    double hardening_modulus = 0.0;      ///< H, the linear term's slope d sigma_y/d eps_p, Pa
    double hardening_coefficient = 0.0;  ///< k of the power term k eps_p^n, Pa
    double hardening_exponent = 1.0;     ///< n of the power term, > 0
    /// Absent: the linear bulk response p = K ln(rho/rho0), K = E/(3(1 - 2 nu)).
    std::optional<MieGruneisen> eos;
  };
  /// The case-file keys (and an optional [eos] table, kMieGruneisenParameters).
  static constexpr std::array<Parameter<Params>, 7> parameters{{
      {"density", &Params::density, "kg/m^3", above(0), "rho0, the reference density (and the EOS's)"},
      {"youngs_modulus", &Params::youngs_modulus, "Pa", above(0), "E, Young's modulus"},
      {"poisson_ratio", &Params::poisson_ratio, "1", between(-1, Bound::open, 0.5, Bound::open), "nu, Poisson's ratio"},
      {"yield_stress", &Params::yield_stress, "Pa", above(0), "Y, the flow stress at eps_p = 0"},
      {"hardening_modulus", &Params::hardening_modulus, "Pa", at_least(0), "H, the slope of the linear hardening term",
       Need::optional},
      {"hardening_coefficient", &Params::hardening_coefficient, "Pa", at_least(0),
       "k of the power term k eps_p^n (give it with hardening_exponent)", Need::optional},
      {"hardening_exponent", &Params::hardening_exponent, "1", above(0),
       "n of the power term k eps_p^n (give it with hardening_coefficient)", Need::optional},
  }};

  // update, initial_state, the wave speeds, stored and contact energy, the moduli: J2Law.
  // State (stress, plastic_strain; density and energy are inputs from the particle),
  // state_names, pack and unpack: J2Variables.

  /// Throws std::invalid_argument naming the parameter when it is out of its physical range.
  explicit VonMises(const Params& p);

  /// sigma_y = Y + H eps_p + k eps_p^n (H = k = 0: perfect plasticity).
  double flow_stress(double eps_p) const { return flow_at(0.0, 0.0).stress(eps_p); }

  /// The flow stress (no temperature or rate dependence): stress(eps_p) = Y + H eps_p + k eps_p^n,
  /// slope(eps_p) = H + n k eps_p^(n-1).
  struct FlowAt {
    double y, h, k, n;
    double stress(double eps_p) const { return y + h * eps_p + (k > 0 ? k * std::pow(std::max(eps_p, 0.0), n) : 0.0); }
    double slope(double eps_p) const { return h + (k > 0 ? n * k * std::pow(eps_p, n - 1.0) : 0.0); }
  };
  FlowAt flow_at(double /*temperature*/, double /*strain_rate*/) const {
    return {p_.yield_stress, p_.hardening_modulus, p_.hardening_coefficient, p_.hardening_exponent};
  }

  const Params& params() const { return p_; }

 private:
  Params p_;
};

}  // namespace gransph::materials
