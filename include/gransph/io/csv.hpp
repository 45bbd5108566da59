#pragma once
// The one CSV row writer of gransph's outputs (histories, probes, point paths, band tables, the
// discovery overlay): cells separated by commas, a row ended by a newline. A number is written as
// std::ostream writes it at the row's precision (%g-like: at most `precision` significant
// digits), a NaN as "nan" whatever its sign, an absent optional as an empty cell, a string as it
// is (the names gransph writes hold no comma or quote).
#include <cmath>
#include <cstdint>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace gransph::io {

class CsvRow {
 public:
  explicit CsvRow(int precision) { os_.precision(precision); }

  CsvRow& cell(double x) {
    sep();
    if (std::isnan(x))
      os_ << "nan";
    else
      os_ << x;
    return *this;
  }
  CsvRow& cell(std::int64_t n) {
    sep();
    os_ << n;
    return *this;
  }
  CsvRow& cell(std::string_view s) {
    sep();
    os_ << s;
    return *this;
  }
  CsvRow& cell(const std::optional<double>& x) { return x ? cell(*x) : cell(std::string_view()); }
  /// Several cells in order (integers as integers, other numbers as doubles).
  template <class... T>
  CsvRow& cells(const T&... v) {
    (add(v), ...);
    return *this;
  }
  /// The row with its newline.
  std::string str() const { return os_.str() + '\n'; }

 private:
  template <class T>
  void add(const T& v) {
    if constexpr (std::is_integral_v<T>)
      cell(static_cast<std::int64_t>(v));
    else if constexpr (std::is_convertible_v<T, std::string_view>)
      cell(std::string_view(v));
    else
      cell(v);
  }
  void sep() {
    if (!first_) os_ << ',';
    first_ = false;
  }
  std::ostringstream os_;
  bool first_ = true;
};

/// A header row: the names separated by commas, with its newline.
inline std::string csv_header(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t k = 0; k < names.size(); ++k) s += (k ? "," : "") + names[k];
  return s + '\n';
}

}  // namespace gransph::io
