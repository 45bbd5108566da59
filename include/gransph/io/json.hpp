#pragma once
// The one JSON writer of gransph's outputs (summary.json, bands.json, the discovery report.json):
// a text built front to back, value by value. Strings are escaped as JSON requires (quote,
// backslash, control characters; other bytes, UTF-8 included, pass through); numbers are
// printf's %.<precision>g, the precision fixed per writer (each output keeps the digits it has
// always had), and a number that is not finite is written null (JSON has no inf or nan).
//
// Layout: elements of an object or array follow each other as ", " on one line; `line(n)` makes
// the next element, or the closing bracket, start a new line indented by n spaces. A key and its
// value are separated by ": ".
#include <string>
#include <string_view>
#include <vector>

namespace gransph::io {

/// `s` between double quotes with the escapes JSON strings and TOML basic strings share: " and the backslash
/// escaped, the control characters U+0000-U+001F as \b \f \n \r \t or \u00xx, and DEL (U+007F)
/// as \u007f if `escape_del` (TOML requires it, JSON does not); every other byte unchanged.
std::string quote_escaped(std::string_view s, bool escape_del);
/// `s` as a JSON string, quotes included: " and \ escaped, the control characters U+0000-U+001F
/// as \b \f \n \r \t or \u00XX; every other byte unchanged.
std::string json_quote(std::string_view s);
/// `x` as %.<precision>g, or null when it is not finite.
std::string json_number(double x, int precision);

class JsonWriter {
 public:
  explicit JsonWriter(int precision) : precision_(precision) {}

  JsonWriter& begin_object();
  JsonWriter& end_object();
  JsonWriter& begin_array();
  JsonWriter& end_array();
  /// The key of the next value (inside an object).
  JsonWriter& key(std::string_view k);
  JsonWriter& string(std::string_view s);
  JsonWriter& number(double x);
  JsonWriter& integer(long long x);
  JsonWriter& boolean(bool b);
  JsonWriter& null();
  /// The next element or closing bracket starts a new line indented by `indent` spaces.
  JsonWriter& line(int indent);

  /// The text so far (complete once every object and array is closed).
  const std::string& str() const { return out_; }

 private:
  /// Before an element: the separator after the previous one (or the key's ": "), and the new
  /// line if one was asked for.
  void element();
  void close(char bracket);

  std::string out_;
  std::vector<int> counts_;  ///< elements written in each open container, innermost last
  int precision_;
  int indent_ = -1;  ///< the pending new line's indent (-1: none)
  bool after_key_ = false;
};

}  // namespace gransph::io
