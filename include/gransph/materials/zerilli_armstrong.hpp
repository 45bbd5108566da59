#pragma once
// Copper of Gailly & Espinosa (2001), Table 5, read as documented in cases/materials/README.md:
// Zerilli-Armstrong (1987) FCC flow stress with J2 plasticity (radial return), temperature from
// adiabatic heating of plastic work, and the Mie-Grueneisen EOS for the pressure.
#include <algorithm>
#include <array>
#include <cmath>
#include <string_view>

#include "gransph/core/types.hpp"
#include "gransph/materials/j2_plasticity.hpp"
#include "gransph/materials/mie_gruneisen.hpp"

namespace gransph::materials {

struct ZerilliArmstrong : J2Law<ZerilliArmstrong, J2HeatedVariables> {
  static constexpr std::string_view model = "zerilli_armstrong";

  struct Params {
    double density = 8600.0;             ///< rho0, kg/m^3
    double youngs_modulus = 125e9;       ///< Pa (with poisson_ratio: the shear modulus)
    double poisson_ratio = 0.359;        ///< -
    double c1 = 46.5e6;                  ///< Pa
    double c2 = 890e6;                   ///< Pa
    double c3 = 0.0028;                  ///< 1/K
    double c4 = 1.15e-4;                 ///< 1/K
    double c5 = 0.0;                     ///< Pa
    double reference_strain_rate = 1.0;  ///< epsdot0, 1/s
    double taylor_quinney = 0.9;         ///< share of plastic work turned into heat, -
    double specific_heat = 385.0;        ///< J/(kg K)
    double initial_temperature = 298.0;  ///< K
    MieGruneisen eos{8600.0, 3958.0, 1.497, 0.0, 0.0, 2.0, 0.0};
  };
  /// The case-file keys (all required) and the required [eos] table (kMieGruneisenParameters).
  static constexpr std::array<Parameter<Params>, 12> parameters{{
      {"density", &Params::density, "kg/m^3", above(0), "rho0, the reference density (and the EOS's)"},
      {"youngs_modulus", &Params::youngs_modulus, "Pa", above(0), "E, Young's modulus (with nu: the shear modulus)"},
      {"poisson_ratio", &Params::poisson_ratio, "1", between(-1, Bound::open, 0.5, Bound::open), "nu, Poisson's ratio"},
      {"c1", &Params::c1, "Pa", at_least(0), "C1, the athermal yield stress (Table 5)"},
      {"c2", &Params::c2, "Pa", at_least(0), "C2, the hardening coefficient of sqrt(eps_p) (Table 5)"},
      // Priors: Table 5's C3 and C4 (Zerilli & Armstrong's OFHC copper) within a factor of about 5.
      {"c3",
       &Params::c3,
       "1/K",
       at_least(0),
       "C3, the thermal softening (Table 5)",
       Need::required,
       {between(5e-4, Bound::closed, 0.01, Bound::closed), true}},
      {"c4",
       &Params::c4,
       "1/K",
       at_least(0),
       "C4, the strain-rate sensitivity (Table 5)",
       Need::required,
       {between(2e-5, Bound::closed, 5e-4, Bound::closed), true}},
      {"c5", &Params::c5, "Pa", at_least(0), "C5, an added constant stress (Table 5)"},
      {"reference_strain_rate", &Params::reference_strain_rate, "1/s", above(0), "epsdot0, the reference strain rate"},
      {"taylor_quinney", &Params::taylor_quinney, "1", between(0, Bound::closed, 1, Bound::closed),
       "the share of plastic work turned into heat"},
      {"specific_heat", &Params::specific_heat, "J/(kg K)", above(0), "c_p, the specific heat"},
      {"initial_temperature", &Params::initial_temperature, "K", above(0), "T0, the temperature the bodies start at"},
  }};
  static constexpr std::array<Relation<Params>, 1> relations{{
      {"c1", &Params::c1, [](const Params& p) { return p.c1 + p.c5 > 0; },
       "> 0 together with c5 (the initial yield stress)"},
  }};

  // update, initial_state, the wave speeds, stored and contact energy, the moduli: J2Law.
  // State (stress, plastic_strain, temperature; density and energy are inputs from the
  // particle), state_names, pack and unpack: J2HeatedVariables.

  /// Throws std::invalid_argument naming the parameter when it is out of its physical range.
  explicit ZerilliArmstrong(const Params& p);

  /// Zerilli-Armstrong FCC flow stress (Table 5):
  /// sigma_y = C1 + C2 sqrt(eps_p) exp(-C3 T + C4 T ln(epsdot*)) + C5, epsdot* = max(epsdot/epsdot0, 1).
  double flow_stress(double eps_p, double temperature, double strain_rate) const {
    return flow_at(temperature, strain_rate).stress(eps_p);
  }

  /// The flow stress at one temperature and strain rate: stress(eps_p) = C1 + C2 sqrt(eps_p) f + C5
  /// with f = exp(-C3 T + C4 T ln(epsdot*)), slope(eps_p) = C2 f / (2 sqrt(eps_p)).
  struct FlowAt {
    double c1, c2, f, c5, hardening;  ///< hardening = C2 f
    double stress(double eps_p) const { return c1 + c2 * std::sqrt(std::max(eps_p, 0.0)) * f + c5; }
    double slope(double eps_p) const { return 0.5 * hardening / std::sqrt(eps_p); }
  };
  FlowAt flow_at(double temperature, double strain_rate) const;

  const Params& params() const { return p_; }

 private:
  Params p_;
};

}  // namespace gransph::materials
