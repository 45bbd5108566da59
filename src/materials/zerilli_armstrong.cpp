#include "gransph/materials/zerilli_armstrong.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "gransph/core/tensor.hpp"
#include "gransph/materials/objective.hpp"
#include "gransph/materials/require.hpp"

namespace gransph::materials {


ZerilliArmstrong::ZerilliArmstrong(const Params& p) : p_(p) {
  require_param(std::isfinite(p.density) && p.density > 0, "density", p.density, "> 0 (kg/m^3)");
  require_param(std::isfinite(p.youngs_modulus) && p.youngs_modulus > 0, "youngs_modulus", p.youngs_modulus, "> 0 (Pa)");
  require_param(p.poisson_ratio > -1 && p.poisson_ratio < 0.5, "poisson_ratio", p.poisson_ratio, "in (-1, 0.5)");
  require_param(p.c1 >= 0, "c1", p.c1, ">= 0 (Pa)");
  require_param(p.c2 >= 0, "c2", p.c2, ">= 0 (Pa)");
  require_param(p.c3 >= 0, "c3", p.c3, ">= 0 (1/K)");
  require_param(p.c4 >= 0, "c4", p.c4, ">= 0 (1/K)");
  require_param(p.c5 >= 0, "c5", p.c5, ">= 0 (Pa)");
  require_param(p.c1 + p.c5 > 0, "c1", p.c1, "> 0 together with c5 (the initial yield stress)");
  require_param(p.reference_strain_rate > 0, "reference_strain_rate", p.reference_strain_rate, "> 0 (1/s)");
  require_param(p.taylor_quinney >= 0 && p.taylor_quinney <= 1, "taylor_quinney", p.taylor_quinney, "in [0, 1]");
  require_param(p.specific_heat > 0, "specific_heat", p.specific_heat, "> 0 (J/(kg K))");
  require_param(p.initial_temperature > 0, "initial_temperature", p.initial_temperature, "> 0 (K)");
  require_param(p.eos.rho0 > 0, "eos_density", p.eos.rho0, "> 0 (kg/m^3)");
  require_param(p.eos.c > 0, "sound_speed", p.eos.c, "> 0 (m/s)");
  require_param(p.eos.gamma0 >= 0, "gruneisen_gamma0", p.eos.gamma0, ">= 0");
  G_ = p.youngs_modulus / (2.0 * (1.0 + p.poisson_ratio));
}

ZerilliArmstrong::State ZerilliArmstrong::initial_state() const {
  State s;
  s.temperature = p_.initial_temperature;
  s.density = p_.density;
  return s;
}

double ZerilliArmstrong::flow_stress(double eps_p, double temperature, double strain_rate) const {
  const double rate = std::max(strain_rate / p_.reference_strain_rate, 1.0);
  return p_.c1 + p_.c2 * std::sqrt(std::max(eps_p, 0.0)) *
                     std::exp(-p_.c3 * temperature + p_.c4 * temperature * std::log(rate)) +
         p_.c5;
}

ZerilliArmstrong::State ZerilliArmstrong::update(const State& s0, const Mat3& D, const Mat3& W, double dt) const {
  State s = s0;
  const Mat3 Dd = deviator(D);
  const Mat3 S0 = deviator(rotate_hughes_winget(s0.stress, W, dt));
  const Mat3 S_trial = S0 + 2.0 * G_ * dt * Dd;
  const double q_trial = std::sqrt(1.5 * ddot(S_trial, S_trial));
  const double rate = std::sqrt(2.0 / 3.0 * ddot(Dd, Dd));
  Mat3 S = S_trial;
  double deps = 0.0;
  if (q_trial > flow_stress(s0.plastic_strain, s0.temperature, rate)) {
    // Radial return: g(d) = q_trial - 3 G d - sigma_y(eps_p + d) = 0. g decreases monotonically
    // on [0, q_trial/(3G)] and changes sign there, so Newton's method kept inside the bracket
    // converges; sigma_y' = C2 exp(..) / (2 sqrt(eps_p + d)).
    const double hardening = p_.c2 * std::exp(-p_.c3 * s0.temperature +
                                              p_.c4 * s0.temperature *
                                                  std::log(std::max(rate / p_.reference_strain_rate, 1.0)));
    auto g = [&](double d) { return q_trial - 3.0 * G_ * d - flow_stress(s0.plastic_strain + d, s0.temperature, rate); };
    double lo = 0.0, hi = q_trial / (3.0 * G_), d = 0.5 * hi;
    for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) {
      const double gd = g(d);
      if (gd == 0.0) break;
      (gd > 0 ? lo : hi) = d;
      const double slope = -3.0 * G_ - 0.5 * hardening / std::sqrt(s0.plastic_strain + d);
      const double next = d - gd / slope;
      const double prev = d;
      d = (next > lo && next < hi) ? next : 0.5 * (lo + hi);
      if (std::abs(d - prev) <= 1e-15 * d) break;
    }
    deps = d;
    S = S_trial * (1.0 - 3.0 * G_ * deps / q_trial);
  }
  const double sy = flow_stress(s0.plastic_strain + deps, s0.temperature, rate);
  s.plastic_strain = s0.plastic_strain + deps;
  s.density = s0.density * std::exp(-D.trace() * dt);
  s.temperature = s0.temperature + p_.taylor_quinney * sy * deps / (s.density * p_.specific_heat);
  const double p = p_.eos.pressure(s.density, p_.eos.rho0 * s0.energy);
  s.stress = S - p * Mat3::Identity();
  return s;
}

double ZerilliArmstrong::bulk_sound_speed(const State& s, double rho) const {
  return std::sqrt(std::max(p_.eos.dp_drho(rho, p_.eos.rho0 * s.energy), 0.1 * p_.eos.c * p_.eos.c));
}

double ZerilliArmstrong::wave_speed(const State& s, double rho) const {
  const double cb = bulk_sound_speed(s, rho);
  return std::sqrt(cb * cb + 4.0 * G_ / (3.0 * rho));
}

double ZerilliArmstrong::stored_energy(const State& s) const {
  const Mat3 S = deviator(s.stress);
  const double p = pressure(s.stress);
  return ddot(S, S) / (4.0 * G_) + p * p / (2.0 * p_.eos.rho0 * p_.eos.c * p_.eos.c);
}

}  // namespace gransph::materials
