#pragma once
// The registry of candidate effects (issue 6): switchable terms of the laws, each with its
// physical meaning, its parameters (bounds, scale) and the off values at which the law is, bit for
// bit, the law without the term (unit test "effects are bitwise neutral when off"). A term can
// have several parameters: switched ones (an off value each; the term is off when all are) and
// companions (the term's form, not switched: held at the case's value while the term is off and
// fitted with it when it is added; e.g. the cap's B with the eta^n factor).
#include <cmath>
#include <string>
#include <vector>

#include "gransph/discovery/measurements.hpp"

namespace gransph::discovery {

struct EffectParameter {
  FitParameter fit;  ///< name (the law's parameter), bounds and scale
  double off = 0.0;  ///< the value that removes the term; NaN: a companion
  std::string unit;
  bool switched() const { return !std::isnan(off); }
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
