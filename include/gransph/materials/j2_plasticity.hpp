#pragma once
// J2 (von Mises) plasticity, written once for every metal law: zerilli_armstrong, johnson_cook
// and von_mises differ only in their flow stress sigma_y(eps_p, T, epsdot) and its slope
// d sigma_y / d eps_p. Here are the rest: the Hughes-Winget rotation, the deviatoric elastic
// trial, the radial return (a scalar Newton iteration for the plastic increment kept inside its
// bracket), adiabatic heating by the Taylor-Quinney share of the plastic work, and the pressure
// at rho_{n+1} = rho_n exp(-tr D dt), from the Mie-Grueneisen EOS or the linear bulk response.
#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <optional>
#include <string_view>

#include "gransph/core/tensor.hpp"
#include "gransph/core/types.hpp"
#include "gransph/materials/mie_gruneisen.hpp"
#include "gransph/materials/objective.hpp"
#include "gransph/materials/state_layout.hpp"
#include "gransph/materials/update.hpp"

namespace gransph::materials {

/// State of a J2 law without temperature (von_mises). Density and energy are inputs from the
/// particle (SPH continuity and energy equation); the law returns stress and plastic strain.
struct J2State {
  Mat3 stress = Mat3::Zero();   ///< Pa, tension positive
  double plastic_strain = 0.0;  ///< equivalent plastic strain, -
  double density = 0.0;         ///< kg/m^3 (input)
  double energy = 0.0;          ///< specific internal energy, J/kg (input)
};

/// State of a J2 law heated by its plastic work (zerilli_armstrong, johnson_cook).
struct J2HeatedState {
  Mat3 stress = Mat3::Zero();   ///< Pa, tension positive
  double plastic_strain = 0.0;  ///< equivalent plastic strain, -
  double temperature = 0.0;     ///< K
  double density = 0.0;         ///< kg/m^3 (input)
  double energy = 0.0;          ///< specific internal energy, J/kg (input)
};

/// The internal variables of the material-point contract, for the laws to inherit.
inline constexpr StateLayout kJ2Layout{
    StateField<J2State, double>{"plastic_strain", &J2State::plastic_strain, "1", "equivalent plastic strain"}};
inline constexpr StateLayout kJ2HeatedLayout{
    StateField<J2HeatedState, double>{"plastic_strain", &J2HeatedState::plastic_strain, "1",
                                      "equivalent plastic strain"},
    StateField<J2HeatedState, double>{"temperature", &J2HeatedState::temperature, "K", "temperature"}};
struct J2Variables : StateVariables<J2State, kJ2Layout> {
  using State = J2State;
};
struct J2HeatedVariables : StateVariables<J2HeatedState, kJ2HeatedLayout> {
  using State = J2HeatedState;
};

/// A law's flow stress frozen at one step's temperature and strain rate: `stress(eps_p)` and
/// `slope(eps_p)` (d sigma_y / d eps_p, >= 0; the return calls it only at eps_p > 0, so a slope
/// infinite at eps_p = 0, as for sqrt(eps_p) or eps_p^n with n < 1, is never evaluated there).
template <class L>
concept J2Flow = requires(const L& law, double x) {
  { law.flow_at(x, x).stress(x) } -> std::convertible_to<double>;
  { law.flow_at(x, x).slope(x) } -> std::convertible_to<double>;
};

/// Everything of a J2 law but its flow stress: elastic constants, heating, pressure.
class J2Plasticity {
 public:
  /// Heating by plastic work: a share taylor_quinney of sigma_y d eps_p raises the temperature
  /// (from initial_temperature) at specific heat specific_heat.
  struct Heat {
    double taylor_quinney = 0.9;         ///< -
    double specific_heat = 0.0;          ///< J/(kg K)
    double initial_temperature = 298.0;  ///< K
  };

  /// The arguments come checked from the law's parameter table (check_parameters); only the
  /// EOS's rho0 is checked here. Without an EOS the pressure is the linear bulk response p = K ln(rho/rho0),
  /// K = E/(3(1 - 2 nu)), rho0 = density.
  J2Plasticity(double density, double youngs_modulus, double poisson_ratio, const std::optional<Heat>& heat,
               const std::optional<MieGruneisen>& eos);

  /// The law's start: zero stress and plastic strain at the reference density (and the initial
  /// temperature).
  template <class State>
  State initial_state() const {
    State s;
    if constexpr (requires { s.temperature; }) s.temperature = heat_.initial_temperature;
    s.density = rho0_;
    return s;
  }

  /// One step: deviatoric stress by Hughes-Winget rotation and elastic trial, J2 radial return
  /// q_trial - 3 G d eps_p = sigma_y(eps_p + d eps_p) with the flow stress at the start-of-step
  /// temperature and the strain rate sqrt(2/3 D':D'); temperature raised by
  /// taylor_quinney sigma_y d eps_p / (rho_{n+1} c_p); pressure at rho_{n+1} = rho_n exp(-tr D dt)
  /// and the start-of-step energy.
  template <J2Flow Law, class State>
  State update(const Law& law, const State& s0, const Mat3& D, const Mat3& W, double dt) const;

  /// Pressure (Pa, compression positive) at density rho and specific internal energy e.
  double pressure(double rho, double e) const {
    if (eos_) return eos_->pressure(rho, eos_->rho0 * e);
    return K_ * std::log(rho / rho0_);
  }
  /// sqrt(dp/drho): the EOS's (floored at 0.1 C^2) or sqrt(K/rho), m/s.
  double bulk_sound_speed(double rho, double e) const {
    if (eos_) return std::sqrt(std::max(eos_->dp_drho(rho, eos_->rho0 * e), 0.1 * eos_->c * eos_->c));
    return std::sqrt(K_ / rho);
  }
  /// sqrt(c_b^2 + 4G/(3 rho)), m/s.
  double wave_speed(double rho, double e) const {
    const double cb = bulk_sound_speed(rho, e);
    return std::sqrt(cb * cb + 4.0 * G_ / (3.0 * rho));
  }
  /// The contact stiffness: the P-wave modulus K0 + 4G/3 of the reference state, K0 = rho0 C^2
  /// (the EOS) or K, not the current one, whose elastic stiffening would make the contact energy
  /// path-dependent (cases/README.md "Contact and surface loads"), Pa.
  double contact_modulus() const { return (eos_ ? eos_->rho0 * eos_->c * eos_->c : K_) + 4.0 * G_ / 3.0; }
  /// Recoverable energy per unit volume S:S/(4G) + p^2/(2 K0), K0 = rho0 C^2 (the EOS
  /// linearised) or K, J/m^3.
  double stored_energy(const Mat3& stress) const {
    const Mat3 S = deviator(stress);
    const double p = gransph::pressure(stress);
    if (eos_) return ddot(S, S) / (4.0 * G_) + p * p / (2.0 * eos_->rho0 * eos_->c * eos_->c);
    return ddot(S, S) / (4.0 * G_) + p * p / (2.0 * K_);
  }

  double shear_modulus() const { return G_; }
  /// K = E/(3(1 - 2 nu)), of the linear bulk response (Pa).
  double bulk_modulus() const { return K_; }
  bool has_eos() const { return eos_.has_value(); }

 private:
  double rho0_, G_, K_;
  Heat heat_;
  std::optional<MieGruneisen> eos_;
};

template <J2Flow Law, class State>
State J2Plasticity::update(const Law& law, const State& s0, const Mat3& D, const Mat3& W, double dt) const {
  constexpr bool heated = requires { s0.temperature; };
  State s = s0;
  const Mat3 Dd = deviator(D);
  const Mat3 S0 = deviator(rotate_hughes_winget(s0.stress, W, dt));
  const Mat3 S_trial = S0 + 2.0 * G_ * dt * Dd;
  const double q_trial = std::sqrt(1.5 * ddot(S_trial, S_trial));
  const double rate = std::sqrt(2.0 / 3.0 * ddot(Dd, Dd));
  double T0 = 0.0;
  if constexpr (heated) T0 = s0.temperature;
  const auto flow = law.flow_at(T0, rate);
  Mat3 S = S_trial;
  double deps = 0.0;
  if (q_trial > flow.stress(s0.plastic_strain)) {
    // Radial return: g(d) = q_trial - 3 G d - sigma_y(eps_p + d) = 0. g decreases monotonically
    // on [0, q_trial/(3G)] and changes sign there (sigma_y >= 0, non-decreasing), so Newton's
    // method kept inside the bracket converges; d stays strictly inside (0, q_trial/(3G)), where
    // the slope is finite.
    auto g = [&](double d) { return q_trial - 3.0 * G_ * d - flow.stress(s0.plastic_strain + d); };
    double lo = 0.0, hi = q_trial / (3.0 * G_), d = 0.5 * hi;
    for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) {
      const double gd = g(d);
      if (gd == 0.0) break;
      (gd > 0 ? lo : hi) = d;
      const double slope = -3.0 * G_ - flow.slope(s0.plastic_strain + d);
      const double next = d - gd / slope;
      const double prev = d;
      d = (next > lo && next < hi) ? next : 0.5 * (lo + hi);
      if (std::abs(d - prev) <= 1e-15 * d) break;
    }
    deps = d;
    S = S_trial * (1.0 - 3.0 * G_ * deps / q_trial);
  }
  s.plastic_strain = s0.plastic_strain + deps;
  s.density = s0.density * std::exp(-D.trace() * dt);
  if constexpr (heated) {
    const double sy = flow.stress(s0.plastic_strain + deps);
    s.temperature = s0.temperature + heat_.taylor_quinney * sy * deps / (s.density * heat_.specific_heat);
  }
  const double p = pressure(s.density, s0.energy);
  s.stress = S - p * Mat3::Identity();
  return s;
}

/// The material-point contract of a J2 law, written once: a law derives from
/// J2Law<Itself, J2Variables or J2HeatedVariables>, builds it from its J2Plasticity and supplies
/// its Params and `flow_at(T, rate)`; the update, the initial state, the wave speeds, the stored
/// energy, the contact modulus and the moduli come from here.
template <class Law, class Variables>
class J2Law : public Variables {
 public:
  using State = typename Variables::State;
  State initial_state() const { return j2_.template initial_state<State>(); }
  /// The shared J2 step (J2Plasticity::update) with the law's flow stress; never fails (the
  /// radial return is a bracketed scalar Newton iteration).
  Update<State> update(const State& s0, const Mat3& D, const Mat3& W, double dt) const {
    return {j2_.update(static_cast<const Law&>(*this), s0, D, W, dt)};
  }
  /// sqrt((K_s + 4G/3)/rho), m/s
  double wave_speed(const State& s, double rho) const { return j2_.wave_speed(rho, s.energy); }
  /// sqrt(dp/drho), m/s
  double bulk_sound_speed(const State& s, double rho) const { return j2_.bulk_sound_speed(rho, s.energy); }
  /// Recoverable energy per unit volume, S:S/(4G) + p^2/(2 K0), J/m^3.
  double stored_energy(const State& s) const { return j2_.stored_energy(s.stress); }
  /// The contact stiffness: the reference state's P-wave modulus (J2Plasticity::contact_modulus), Pa.
  double contact_modulus(const State&) const { return j2_.contact_modulus(); }
  double shear_modulus() const { return j2_.shear_modulus(); }
  double bulk_modulus() const { return j2_.bulk_modulus(); }

 protected:
  explicit J2Law(const J2Plasticity& j2) : j2_(j2) {}

 private:
  J2Plasticity j2_;
};

}  // namespace gransph::materials
