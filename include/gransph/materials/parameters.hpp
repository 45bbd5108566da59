#pragma once
// The parameter table of a law: one row per case-file key, naming the Params member it fills,
// its SI unit, its physical bounds and a one-line meaning. The case reader, the validation, the
// parameter tables of cases/materials/README.md (`gransph laws`), the discovery registry's
// bounds and set_parameter all read these rows, so a parameter is written once.
#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <string_view>

namespace gransph::materials {

/// How a bound limits: not at all, excluding the bound value, or including it.
enum class Bound : unsigned char { none, open, closed };

/// The physical range of a parameter: lower and upper bound, each none, open or closed.
struct Range {
  double lower = 0.0, upper = 0.0;
  Bound lower_kind = Bound::none, upper_kind = Bound::none;

  constexpr bool contains(double x) const {
    if (lower_kind == Bound::open && !(x > lower)) return false;
    if (lower_kind == Bound::closed && !(x >= lower)) return false;
    if (upper_kind == Bound::open && !(x < upper)) return false;
    if (upper_kind == Bound::closed && !(x <= upper)) return false;
    return true;
  }
  /// "> 0", ">= 0", "< 1", "in (-1, 0.5)", "in [0, 1)", "finite" (numbers as %g).
  std::string text() const;
};

constexpr Range any() { return {}; }
constexpr Range above(double lo) { return {lo, 0.0, Bound::open, Bound::none}; }       ///< (lo, inf)
constexpr Range at_least(double lo) { return {lo, 0.0, Bound::closed, Bound::none}; }  ///< [lo, inf)
constexpr Range between(double lo, Bound lk, double hi, Bound hk) { return {lo, hi, lk, hk}; }

/// Whether a case file must give the key, or may leave it out (the Params default then holds).
enum class Need : unsigned char { required, optional };

/// What a value of the parameter is expected to be, beyond what the law allows: the range a
/// physically plausible material has, and whether the Params default is a calibrated value (the
/// paper's). The discovery workflow measures a fitted value against both (its look-alike warning,
/// cases/README.md "Discrepancy workflow"); `gransph laws` prints them.
struct Prior {
  Range plausible = any();  ///< finite: no prior stated
  bool calibrated = false;  ///< the Params default is the calibrated value
};

/// The type-erased part of a row: what the reader, the README and discovery need to know.
struct ParameterInfo {
  std::string_view name;  ///< case-file key
  std::string_view unit;  ///< SI; "1" for a pure number
  Range range;
  std::string_view description;  ///< one line
  Need need = Need::required;
  std::string_view table = {};  ///< the sub-table the key is in ("eos"), empty at the material's level
  Range plausible = any();      ///< the prior's plausible range (any(): none stated)
  std::optional<double> calibrated = std::nullopt;  ///< the calibrated value, where there is one
  /// "name = value must be <range> (unit)", the validation message.
  std::string violation(double value) const;
};

/// One row of a law's table: the info and the Params member it fills.
template <class P>
struct Parameter {
  std::string_view name;
  double P::*member;
  std::string_view unit;
  Range range;
  std::string_view description;
  Need need = Need::required;
  Prior prior = {};

  /// The calibrated value is the Params default's (one number, written once).
  ParameterInfo info() const {
    return {name, unit, range,           description,
            need, {},   prior.plausible, prior.calibrated ? std::optional<double>(P{}.*member) : std::nullopt};
  }
};

/// A constraint between parameters, checked after every row's range: `ok(p)` must hold, else
/// the message is "name = value must be <must>" (name the member it is reported at).
template <class P>
struct Relation {
  std::string_view name;
  double P::*member;
  bool (*ok)(const P&);
  std::string_view must;
};

/// "name = value must be must" (value with 6 significant digits).
std::string violation_text(std::string_view name, double value, std::string_view must);

/// A parameter that failed its check: the key it is reported at and the message.
struct Violation {
  std::string key;
  std::string message;
};

/// The first row (in table order) whose value is not finite or out of its range; nullopt when
/// every row's value is valid.
template <class P, std::size_t N>
std::optional<Violation> check_rows(const P& p, const std::array<Parameter<P>, N>& rows) {
  for (const auto& r : rows) {
    const double v = p.*r.member;
    if (!std::isfinite(v) || !r.range.contains(v)) return Violation{std::string(r.name), r.info().violation(v)};
  }
  return std::nullopt;
}
/// The first relation (in order) that fails.
template <class P, std::size_t N>
std::optional<Violation> check_relations(const P& p, const std::array<Relation<P>, N>& rel) {
  for (const auto& r : rel)
    if (!r.ok(p) || !std::isfinite(p.*r.member))
      return Violation{std::string(r.name), violation_text(r.name, p.*r.member, r.must)};
  return std::nullopt;
}

/// Throw std::invalid_argument with the violation's message (the laws' constructors: a law
/// built from code, not from a file, is checked too).
void throw_violation(const std::optional<Violation>& v);

/// The row whose member is `member` (a compile-time table lookup; the registry of effects names
/// parameters this way).
template <class P, std::size_t N>
constexpr const Parameter<P>* row_of(const std::array<Parameter<P>, N>& rows, double P::*member) {
  for (const auto& r : rows)
    if (r.member == member) return &r;
  return nullptr;
}

}  // namespace gransph::materials
