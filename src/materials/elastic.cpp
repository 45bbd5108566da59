#include "gransph/materials/elastic.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "gransph/core/tensor.hpp"
#include "gransph/materials/law_parameters.hpp"
#include "gransph/materials/objective.hpp"

namespace gransph::materials {

Elastic::Elastic(const Params& p) : p_(p) {
  throw_violation(check_parameters<Elastic>(p));
  K_ = p.youngs_modulus / (3.0 * (1.0 - 2.0 * p.poisson_ratio));
  G_ = p.youngs_modulus / (2.0 * (1.0 + p.poisson_ratio));
  lambda_ = K_ - 2.0 * G_ / 3.0;
}

Update<Elastic::State> Elastic::update(const State& s0, const Mat3& D, const Mat3& W, double dt) const {
  State s;
  s.stress = rotate_hughes_winget(s0.stress, W, dt) + dt * (lambda_ * D.trace() * Mat3::Identity() + 2.0 * G_ * D);
  return {s};
}

double Elastic::wave_speed(const State&, double rho) const { return std::sqrt((K_ + 4.0 * G_ / 3.0) / rho); }

double Elastic::bulk_sound_speed(const State&, double rho) const { return std::sqrt(K_ / rho); }

double Elastic::stored_energy(const State& s) const {
  const double p = pressure(s.stress);
  const Mat3 S = deviator(s.stress);
  return p * p / (2.0 * K_) + ddot(S, S) / (4.0 * G_);
}

}  // namespace gransph::materials
