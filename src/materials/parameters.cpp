#include "gransph/materials/parameters.hpp"

#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace gransph::materials {
namespace {

std::string g(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", x);
  return b;
}

}  // namespace

std::string Range::text() const {
  const bool lo = lower_kind != Bound::none, hi = upper_kind != Bound::none;
  if (lo && hi)
    return "in " + std::string(lower_kind == Bound::open ? "(" : "[") + g(lower) + ", " + g(upper) +
           (upper_kind == Bound::open ? ")" : "]");
  if (lo) return (lower_kind == Bound::open ? "> " : ">= ") + g(lower);
  if (hi) return (upper_kind == Bound::open ? "< " : "<= ") + g(upper);
  return "finite";
}

std::string violation_text(std::string_view name, double value, std::string_view must) {
  std::ostringstream m;
  m.precision(6);
  m << name << " = " << value << " must be " << must;
  return m.str();
}

std::string ParameterInfo::violation(double value) const {
  std::string must = range.text();
  if (unit != "1") must += " (" + std::string(unit) + ")";
  return violation_text(name, value, must);
}

void throw_violation(const std::optional<Violation>& v) {
  if (v) throw std::invalid_argument(v->message);
}

}  // namespace gransph::materials
