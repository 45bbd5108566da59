#pragma once
// Hypoelastic isotropic law, the simplest law written to the material-point contract
// (README "Method"): validated Params, per-particle State, pure update(state0, D, W, dt) const.
#include <array>
#include <string_view>

#include "gransph/core/types.hpp"
#include "gransph/materials/parameters.hpp"
#include "gransph/materials/update.hpp"

namespace gransph::materials {

struct Elastic {
  static constexpr std::string_view model = "elastic";

  struct Params {
    double density = 0.0;         ///< reference density rho0, kg/m^3
    double youngs_modulus = 0.0;  ///< E, Pa
    double poisson_ratio = 0.0;   ///< nu, -
  };
  static constexpr std::array<Parameter<Params>, 3> parameters{{
      {"density", &Params::density, "kg/m^3", above(0), "rho0, the reference density"},
      {"youngs_modulus", &Params::youngs_modulus, "Pa", above(0), "E, Young's modulus"},
      {"poisson_ratio", &Params::poisson_ratio, "1", between(-1, Bound::open, 0.5, Bound::open), "nu, Poisson's ratio"},
  }};
  struct State {
    Mat3 stress = Mat3::Zero();  ///< Cauchy stress, Pa, tension positive
  };

  /// Throws std::invalid_argument naming the parameter when it is out of its physical range.
  explicit Elastic(const Params& p);

  State initial_state() const { return {}; }  ///< zero stress
  /// sigma_{n+1} = Q sigma_n Q^T + dt (lambda tr(D) I + 2 G D), Q the Hughes-Winget rotation;
  /// the integrated form of the Jaumann rate sigma_dot = C:D + W sigma - sigma W. Never fails.
  Update<State> update(const State& s0, const Mat3& D, const Mat3& W, double dt) const;

  /// Longitudinal wave speed sqrt((K + 4G/3)/rho), m/s (time-step limit).
  double wave_speed(const State&, double rho) const;
  double contact_modulus(const State&) const { return K_ + 4.0 * G_ / 3.0; }  ///< P-wave modulus, Pa
  /// Bulk sound speed sqrt(K/rho), m/s (artificial viscosity).
  double bulk_sound_speed(const State&, double rho) const;
  /// Stored elastic energy per unit current volume, p^2/(2K) + S:S/(4G), J/m^3.
  double stored_energy(const State& s) const;

  const Params& params() const { return p_; }
  double bulk_modulus() const { return K_; }
  double shear_modulus() const { return G_; }

 private:
  Params p_;
  double K_, G_, lambda_;
};

}  // namespace gransph::materials
