#pragma once
// The registry of candidate effects: switchable terms of the laws, each with its
// physical meaning, its parameters (bounds, scale) and the off values at which the law is, bit for
// bit, the law without the term (unit test "effects are bitwise neutral when off"). A term can
// have several parameters, each with its off value; the term is off when all are, and the first
// is its primary one (the term's strength).
#include <string>
#include <vector>

#include "gransph/discovery/measurements.hpp"

namespace gransph::discovery {

struct EffectParameter {
  FitParameter fit;  ///< name (the law's parameter), bounds and scale
  double off = 0.0;  ///< the value that removes the term (with the term's other parameters off)
  std::string unit;
};

struct Effect {
  std::string name;     ///< e.g. "rate_dependence"
  std::string law;      ///< the model name of the law that has it ("anand_gu", "zerilli_armstrong")
  std::string meaning;  ///< one line
  std::vector<EffectParameter> parameters;
};

/// Every effect, in a fixed order.
const std::vector<Effect>& effects();
/// The effect of that name; throws InputError listing the names if there is none.
const Effect& effect(const std::string& name);

}  // namespace gransph::discovery
