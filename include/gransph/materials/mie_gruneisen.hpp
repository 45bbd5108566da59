#pragma once
// Mie-Grueneisen equation of state in the LS-DYNA form (EOS_GRUNEISEN), the form of the copper's
// EOS in Gailly & Espinosa (2001), Table 5 (read as documented in cases/materials/README.md).
#include <array>

#include "gransph/materials/parameters.hpp"

namespace gransph::materials {

struct MieGruneisen {
  double rho0 = 0.0;                    ///< reference density, kg/m^3
  double c = 0.0;                       ///< bulk sound speed C, m/s
  double s1 = 0.0, s2 = 0.0, s3 = 0.0;  ///< Hugoniot slope coefficients, -
  double gamma0 = 0.0;                  ///< Grueneisen coefficient, -
  double a = 0.0;                       ///< first-order volume correction to gamma0, -

  /// Pressure (Pa, compression positive) at density rho and internal energy per unit reference
  /// volume E (J/m^3). mu = rho/rho0 - 1. Compressed (mu > 0):
  ///   p = rho0 C^2 mu [1 + (1 - gamma0/2) mu - (a/2) mu^2]
  ///       / [1 - (S1 - 1) mu - S2 mu^2/(mu+1) - S3 mu^3/(mu+1)^2]^2 + (gamma0 + a mu) E;
  /// expanded: p = rho0 C^2 mu + (gamma0 + a mu) E.
  double pressure(double rho, double E) const {
    const double mu = rho / rho0 - 1.0;
    if (mu <= 0.0) return rho0 * c * c * mu + (gamma0 + a * mu) * E;
    const double num = rho0 * c * c * mu * (1.0 + (1.0 - 0.5 * gamma0) * mu - 0.5 * a * mu * mu);
    const double d = 1.0 - (s1 - 1.0) * mu - s2 * mu * mu / (mu + 1.0) - s3 * mu * mu * mu / ((mu + 1.0) * (mu + 1.0));
    return num / (d * d) + (gamma0 + a * mu) * E;
  }

  /// dp/drho at fixed E (for the sound speed), by a central difference of relative step 1e-6.
  double dp_drho(double rho, double E) const {
    const double h = 1e-6 * rho0;
    return (pressure(rho + h, E) - pressure(rho - h, E)) / (2.0 * h);
  }
};

/// The keys of an [eos] table (model = "mie_gruneisen"), all required; rho0 is the material's
/// density.
inline constexpr std::array<Parameter<MieGruneisen>, 6> kMieGruneisenParameters{{
    {"sound_speed", &MieGruneisen::c, "m/s", above(0),
     "C, the bulk sound speed of the Hugoniot u_s = C + S1 u_p + ..."},
    {"s1", &MieGruneisen::s1, "1", any(), "S1, the Hugoniot's linear slope"},
    {"s2", &MieGruneisen::s2, "1", any(), "S2, the Hugoniot's quadratic coefficient"},
    {"s3", &MieGruneisen::s3, "1", any(), "S3, the Hugoniot's cubic coefficient"},
    {"gamma0", &MieGruneisen::gamma0, "1", at_least(0), "gamma0, the Grueneisen coefficient"},
    {"a", &MieGruneisen::a, "1", any(), "a, the first-order volume correction to gamma0"},
}};

}  // namespace gransph::materials
