#pragma once
// Johnson-Cook (1983, 1985) flow stress with the shared J2 plasticity (j2_plasticity.hpp):
// radial return, temperature from adiabatic heating of plastic work, and the pressure from the
// Mie-Grueneisen EOS or, without one, the linear bulk response p = K ln(rho/rho0).
#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string_view>

#include "gransph/core/types.hpp"
#include "gransph/materials/j2_plasticity.hpp"
#include "gransph/materials/mie_gruneisen.hpp"

namespace gransph::materials {

struct JohnsonCook : J2Law<JohnsonCook, J2HeatedVariables> {
  static constexpr std::string_view model = "johnson_cook";

  /// Defaults: OFHC copper, Johnson & Cook (1985): A, B, n, C, m, T_melt, density and specific
  /// heat from the paper; E, nu, the room temperature and taylor_quinney the usual choices.
  struct Params {
    double density = 8960.0;              ///< rho0, kg/m^3
    double youngs_modulus = 124e9;        ///< Pa
    double poisson_ratio = 0.34;          ///< -
    double a = 90e6;                      ///< A, the yield stress at eps_p = 0, Pa
    double b = 292e6;                     ///< B, Pa
    double n = 0.31;                      ///< hardening exponent, -
    double c = 0.025;                     ///< strain-rate coefficient, -
    double reference_strain_rate = 1.0;   ///< epsdot0, 1/s
    double m = 1.09;                      ///< thermal-softening exponent, -
    double room_temperature = 294.0;      ///< T_room, K
    double melting_temperature = 1356.0;  ///< T_melt, K
    double taylor_quinney = 0.9;          ///< share of plastic work turned into heat, -
    double specific_heat = 383.0;         ///< J/(kg K)
    double initial_temperature = 294.0;   ///< K
    /// Absent: the linear bulk response p = K ln(rho/rho0), K = E/(3(1 - 2 nu)).
    std::optional<MieGruneisen> eos;
  };
  /// The case-file keys (all required; an optional [eos] table, kMieGruneisenParameters).
  static constexpr std::array<Parameter<Params>, 14> parameters{{
      {"density", &Params::density, "kg/m^3", above(0), "rho0, the reference density (and the EOS's)"},
      {"youngs_modulus", &Params::youngs_modulus, "Pa", above(0), "E, Young's modulus"},
      {"poisson_ratio", &Params::poisson_ratio, "1", between(-1, Bound::open, 0.5, Bound::open), "nu, Poisson's ratio"},
      {"a", &Params::a, "Pa", above(0), "A, the yield stress at eps_p = 0"},
      {"b", &Params::b, "Pa", at_least(0), "B, the hardening coefficient"},
      {"n", &Params::n, "1", above(0), "n, the hardening exponent"},
      {"c", &Params::c, "1", at_least(0), "C, the strain-rate coefficient"},
      {"reference_strain_rate", &Params::reference_strain_rate, "1/s", above(0), "epsdot0, the reference strain rate"},
      {"m", &Params::m, "1", above(0), "m, the thermal-softening exponent"},
      {"room_temperature", &Params::room_temperature, "K", above(0), "T_room, where thermal softening starts"},
      {"melting_temperature", &Params::melting_temperature, "K", above(0), "T_melt, where the flow stress vanishes"},
      {"taylor_quinney", &Params::taylor_quinney, "1", between(0, Bound::closed, 1, Bound::closed),
       "the share of plastic work turned into heat"},
      {"specific_heat", &Params::specific_heat, "J/(kg K)", above(0), "c_p, the specific heat"},
      {"initial_temperature", &Params::initial_temperature, "K", above(0), "T0, the temperature the bodies start at"},
  }};
  static constexpr std::array<Relation<Params>, 1> relations{{
      {"melting_temperature", &Params::melting_temperature,
       [](const Params& p) { return p.melting_temperature > p.room_temperature; }, "> room_temperature (K)"},
  }};

  // update, initial_state, the wave speeds, stored and contact energy, the moduli: J2Law.
  // State (stress, plastic_strain, temperature; density and energy are inputs from the
  // particle), state_names, pack and unpack: J2HeatedVariables.

  /// Throws std::invalid_argument naming the parameter when it is out of its physical range.
  explicit JohnsonCook(const Params& p);

  /// sigma_y = (A + B eps_p^n)(1 + C ln(epsdot*))(1 - T*^m), epsdot* = max(epsdot/epsdot0, 1),
  /// T* = (T - T_room)/(T_melt - T_room) clipped to [0, 1].
  double flow_stress(double eps_p, double temperature, double strain_rate) const {
    return flow_at(temperature, strain_rate).stress(eps_p);
  }

  /// The flow stress at one temperature and strain rate: stress(eps_p) = (A + B eps_p^n) f,
  /// slope(eps_p) = n B eps_p^(n-1) f, f = (1 + C ln(epsdot*))(1 - T*^m).
  struct FlowAt {
    double a, b, n, f;
    double stress(double eps_p) const { return (a + b * std::pow(std::max(eps_p, 0.0), n)) * f; }
    double slope(double eps_p) const { return n * b * std::pow(eps_p, n - 1.0) * f; }
  };
  FlowAt flow_at(double temperature, double strain_rate) const;

  const Params& params() const { return p_; }

 private:
  Params p_;
};

}  // namespace gransph::materials
