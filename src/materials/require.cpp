#include "gransph/materials/require.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace gransph::materials {

void require_param(bool ok, const char* name, double value, const char* range) {
  if (ok && std::isfinite(value)) return;
  std::ostringstream m;
  m.precision(6);
  m << name << " = " << value << " must be " << range;
  throw std::invalid_argument(m.str());
}

}  // namespace gransph::materials
