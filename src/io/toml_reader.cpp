#include "gransph/io/toml_reader.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "gransph/core/edit_distance.hpp"

namespace gransph::io {

std::string where(const toml::value& v) {
  const auto loc = v.location();
  return loc.file_name() + ":" + std::to_string(loc.line());
}

TableReader::TableReader(const toml::value& v, std::string path) : v_(v), path_(std::move(path)) {
  if (!v_.is_table()) fail("", "expected a table");
}

std::string TableReader::key_path(const std::string& key) const {
  if (path_.empty()) return key;
  if (key.empty()) return path_;
  return path_ + "." + key;
}

void TableReader::fail(const std::string& key, const std::string& what) const {
  const toml::value& at = (!key.empty() && has(key)) ? v_.as_table().at(key) : v_;
  const std::string k = key_path(key);
  throw InputError(where(at) + ": " + (k.empty() ? std::string("top level") : "key '" + k + "'") + ": " + what);
}

bool TableReader::has(const std::string& key) const {
  asked_.insert(key);
  return v_.as_table().count(key) != 0;
}

const toml::value& TableReader::raw(const std::string& key) {
  if (!has(key)) {
    const std::string t = path_.empty() ? std::string("the top level") : "table [" + path_ + "]";
    // A key of the table that is one or two letters off is most likely this one misspelt.
    std::string hint;
    for (const auto& [k, val] : v_.as_table())
      if (!used_.count(k) && edit_distance(k, key) <= 2) {
        hint = "; the table has '" + k + "' at " + where(val) + ": a misspelling of '" + key + "'?";
        break;
      }
    throw InputError(where(v_) + ": key '" + key_path(key) + "': missing (required in " + t + ")" + hint);
  }
  used_.insert(key);
  return v_.as_table().at(key);
}

double TableReader::to_number(const toml::value& x, const std::string& key) const {
  double d;
  if (x.is_floating())
    d = x.as_floating();
  else if (x.is_integer())
    d = static_cast<double>(x.as_integer());
  else
    fail(key, std::string("expected a number, got ") + toml::stringize(x.type()));
  check_finite(d, key);
  return d;
}

double TableReader::number(const std::string& key) { return to_number(raw(key), key); }
double TableReader::number(const std::string& key, double fallback) { return has(key) ? number(key) : fallback; }
double TableReader::positive(const std::string& key) {
  const double d = number(key);
  if (!(d > 0)) fail(key, "must be > 0, got " + toml::format(raw(key)));
  return d;
}
double TableReader::positive(const std::string& key, double fallback) { return has(key) ? positive(key) : fallback; }
double TableReader::non_negative(const std::string& key, double fallback) {
  if (!has(key)) return fallback;
  const double d = number(key);
  if (d < 0) fail(key, "must be >= 0, got " + toml::format(raw(key)));
  return d;
}

long TableReader::integer(const std::string& key, long lo, long hi) {
  const toml::value& x = raw(key);
  if (!x.is_integer()) fail(key, std::string("expected an integer, got ") + toml::stringize(x.type()));
  const auto v = x.as_integer();
  if (v < lo || v > hi)
    fail(key, "must be in " + std::to_string(lo) + ".." + std::to_string(hi) + ", got " + std::to_string(v));
  return static_cast<long>(v);
}
long TableReader::integer(const std::string& key, long lo, long hi, long fallback) {
  return has(key) ? integer(key, lo, hi) : fallback;
}

bool TableReader::boolean(const std::string& key, bool fallback) {
  if (!has(key)) return fallback;
  const toml::value& x = raw(key);
  if (!x.is_boolean()) fail(key, std::string("expected true or false, got ") + toml::stringize(x.type()));
  return x.as_boolean();
}

std::string TableReader::string(const std::string& key) {
  const toml::value& x = raw(key);
  if (!x.is_string()) fail(key, std::string("expected a string, got ") + toml::stringize(x.type()));
  return x.as_string().str;
}
std::string TableReader::string(const std::string& key, const std::string& fallback) {
  return has(key) ? string(key) : fallback;
}

void TableReader::check_finite(double d, const std::string& key) const {
  // A literal beyond the range of a double (1e400) is read as the largest double: not finite either.
  if (!std::isfinite(d) || std::abs(d) >= std::numeric_limits<double>::max())
    fail(key, "must be finite (and within the range of a double)");
}

std::string TableReader::identifier(const std::string& key) {
  const std::string s = string(key);
  const bool ok = !s.empty() && s.size() <= 64 && std::all_of(s.begin(), s.end(), [](unsigned char c) {
    return std::isalnum(c) || c == '_' || c == '-';
  });
  if (!ok)
    fail(key, "\"" + s + "\" is not a name: 1 to 64 of the characters A-Z a-z 0-9 _ - (names become file names)");
  return s;
}

std::string TableReader::choice(const std::string& key, const std::vector<std::string>& choices) {
  const std::string s = string(key);
  for (const auto& c : choices)
    if (c == s) return s;
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : ", ") + ("\"" + c + "\"");
  fail(key, "unknown value \"" + s + "\"; expected one of " + list);
}
std::string TableReader::choice(const std::string& key, const std::vector<std::string>& choices,
                                const std::string& fallback) {
  return has(key) ? choice(key, choices) : fallback;
}

std::vector<double> TableReader::numbers(const std::string& key) {
  const toml::value& x = raw(key);
  if (!x.is_array()) fail(key, std::string("expected an array of numbers, got ") + toml::stringize(x.type()));
  std::vector<double> out;
  for (const auto& e : x.as_array()) {
    if (!e.is_floating() && !e.is_integer()) fail(key, "expected an array of numbers");
    out.push_back(e.is_floating() ? e.as_floating() : static_cast<double>(e.as_integer()));
    check_finite(out.back(), key);
  }
  return out;
}

Vec TableReader::vec(const std::string& key) {
  const auto n = numbers(key);
  if (static_cast<int>(n.size()) != dim)
    fail(key, "expected " + std::to_string(dim) + " numbers, got " + std::to_string(n.size()));
  Vec out;
  for (int d = 0; d < dim; ++d) out[d] = n[static_cast<std::size_t>(d)];
  return out;
}
Vec TableReader::vec(const std::string& key, const Vec& fallback) { return has(key) ? vec(key) : fallback; }

TableReader TableReader::table(const std::string& key) {
  const toml::value& x = raw(key);
  if (!x.is_table()) fail(key, std::string("expected a table, got ") + toml::stringize(x.type()));
  return TableReader(x, key_path(key));
}

std::optional<TableReader> TableReader::optional_table(const std::string& key) {
  if (!has(key)) return std::nullopt;
  return table(key);
}

std::vector<TableReader> TableReader::array_of_tables(const std::string& key) {
  std::vector<TableReader> out;
  if (!has(key)) return out;
  const toml::value& x = raw(key);
  if (!x.is_array())
    fail(key, std::string("expected an array of tables ([[") + key + "]]), got " + toml::stringize(x.type()));
  std::size_t k = 0;
  for (const auto& e : x.as_array()) {
    const std::string p = key_path(key) + "[" + std::to_string(k++) + "]";
    if (!e.is_table()) throw InputError(where(e) + ": key '" + p + "': expected a table");
    out.emplace_back(e, p);
  }
  return out;
}

void TableReader::finish() const {
  for (const auto& [k, val] : v_.as_table()) {
    if (used_.count(k)) continue;
    // The key the reader asked for that is nearest to it (one or two letters off) is most likely
    // the one meant, in a file or a --set alike.
    std::string hint;
    std::size_t best = 3;
    for (const auto& a : asked_)
      if (edit_distance(k, a) < best) {
        best = edit_distance(k, a);
        hint = ": a misspelling of '" + a + "'?";
      }
    throw InputError(where(val) + ": key '" + key_path(k) + "': unknown key" +
                     (path_.empty() ? std::string() : " in table [" + path_ + "]") + hint);
  }
}

void check_utf8(const std::string& text, const std::string& name) {
  // RFC 3629: 1 to 4 bytes, no overlong form, no surrogate, nothing above U+10FFFF. toml11
  // 3.7.1 read past its buffer (ASan: heap-buffer-overflow in location::reset) on an invalid
  // byte inside a literal string, found by tools/fuzz on the experiment reader.
  long line = 1;
  const std::size_t n = text.size();
  for (std::size_t i = 0; i < n;) {
    const auto b = static_cast<unsigned char>(text[i]);
    if (b == '\n') ++line;
    if (b < 0x80) {
      ++i;
      continue;
    }
    const int len = b >= 0xC2 && b <= 0xDF ? 2 : b >= 0xE0 && b <= 0xEF ? 3 : b >= 0xF0 && b <= 0xF4 ? 4 : 0;
    bool ok = len > 0 && i + static_cast<std::size_t>(len) <= n;
    for (int k = 1; ok && k < len; ++k) ok = (static_cast<unsigned char>(text[i + k]) & 0xC0) == 0x80;
    if (ok && len >= 3) {
      const auto c1 = static_cast<unsigned char>(text[i + 1]);
      if (b == 0xE0)
        ok = c1 >= 0xA0;  // overlong
      else if (b == 0xED)
        ok = c1 < 0xA0;  // a surrogate
      else if (b == 0xF0)
        ok = c1 >= 0x90;  // overlong
      else if (b == 0xF4)
        ok = c1 < 0x90;  // above U+10FFFF
    }
    if (!ok) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02X", static_cast<unsigned>(b));
      throw InputError(name + ":" + std::to_string(line) + ": not valid UTF-8 (byte " + hex + " at offset " +
                       std::to_string(i) + "): TOML files are UTF-8 text");
    }
    i += static_cast<std::size_t>(len);
  }
}

void check_nesting(const std::string& text, const std::string& name) {
  int depth = 0;
  long line = 1;
  const std::size_t n = text.size();
  for (std::size_t i = 0; i < n; ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
    } else if (c == '#') {  // a comment, to the end of the line
      while (i + 1 < n && text[i + 1] != '\n') ++i;
    } else if (c == '"' || c == '\'') {
      // A string: basic ("), literal ('), or either multi-line (three quotes); a basic string's
      // backslash escapes the next character. A single-line string ends at the line's end
      // (unterminated: toml11 reports it).
      const std::string close(text.compare(i, 3, std::string(3, c)) == 0 ? 3 : 1, c);
      i += close.size();
      while (i < n && text.compare(i, close.size(), close) != 0) {
        if (text[i] == '\n') {
          if (close.size() == 1) break;
          ++line;
        }
        if (c == '"' && text[i] == '\\' && i + 1 < n) {
          ++i;
          if (text[i] == '\n') ++line;
        }
        ++i;
      }
      if (i < n && text[i] == '\n') {
        --i;  // the newline is counted by the loop
        continue;
      }
      i += close.size() - 1;
      // A multi-line string may end in one or two quotes of its own before its closing three.
      for (int extra = 0; close.size() == 3 && extra < 2 && i + 1 < n && text[i + 1] == c; ++extra) ++i;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxNesting)
        throw InputError(name + ":" + std::to_string(line) + ": arrays and inline tables nest deeper than " +
                         std::to_string(kMaxNesting) + " levels");
    } else if (c == ']' || c == '}') {
      depth = std::max(0, depth - 1);
    }
  }
}

toml::value parse_file(const std::string& path) {
  // A directory (or "") would be read as an empty stream and end in a bare bad_alloc.
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError(path + ": " + (std::filesystem::is_directory(path, ec) ? "is a directory" : "is not a file") +
                     ", not a TOML file");
  std::ifstream file(path, std::ios::binary);
  if (!file) throw InputError(std::string("cannot read case file ") + path);
  std::ostringstream text;
  text << file.rdbuf();
  return parse_text(text.str(), path);
}

toml::value parse_text(const std::string& text, const std::string& name) {
  check_utf8(text, name);
  check_nesting(text, name);
  try {
    std::istringstream in(text);
    return toml::parse(in, name);
  } catch (const toml::syntax_error& e) {
    // file:line first, like every other input error; toml11's own report (with the line's
    // text and a caret) follows.
    throw InputError(name + ":" + std::to_string(e.location().line()) + ": syntax error\n" + e.what());
  } catch (const std::runtime_error& e) {
    throw InputError(std::string("cannot read case file ") + name + ": " + e.what());
  }
}

namespace {
/// The one value of "value = TEXT" parsed as a TOML document, if it parses to exactly that.
std::optional<toml::value> parse_one_value(const std::string& document, const std::string& name) {
  std::istringstream in(document);
  toml::value doc;
  try {
    doc = toml::parse(in, name);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  if (!doc.is_table() || doc.as_table().size() != 1 || !doc.contains("value")) return std::nullopt;
  return doc.at("value");
}

toml::value parse_override_value(const std::string& key, const std::string& text) {
  const std::string name = "--set " + key;
  // One value on one line: a newline would let the value's tail ("\n[evil]") parse as more
  // TOML, which was then dropped without a word.
  for (std::size_t k = 0; k < text.size(); ++k)
    if (std::iscntrl(static_cast<unsigned char>(text[k])))
      throw InputError(name + ": the value holds a control character (code " +
                       std::to_string(static_cast<unsigned char>(text[k])) + ", a newline?) at position " +
                       std::to_string(k) + ": an override is one TOML value on one line");
  const std::string document = "value = " + text + "\n";
  check_utf8(document, name);
  check_nesting(document, name);
  if (auto v = parse_one_value(document, name)) return *v;
  // A bare word (e.g. --set sph.kernel=wendland_c2) is taken as a string.
  const std::string quoted = "value = \"" + text + "\"\n";
  if (auto v = parse_one_value(quoted, name)) return *v;
  std::istringstream in(quoted);
  try {
    toml::parse(in, name);
  } catch (const std::exception& e) {
    throw InputError(name + ": cannot parse value '" + text + "': " + e.what());
  }
  throw InputError(name + ": cannot parse value '" + text + "': not a single TOML value");
}

/// The element `seg` of an array in an override's key: by index, or by the `name` of a table.
toml::value* array_element(toml::array& arr, const std::string& seg) {
  if (seg.find_first_not_of("0123456789") == std::string::npos) {
    // An index too large to read (bodies.99999999999999999999999) is simply not there.
    std::size_t idx = arr.size();
    std::from_chars(seg.data(), seg.data() + seg.size(), idx);
    return idx < arr.size() ? &arr[idx] : nullptr;
  }
  toml::value* hit = nullptr;
  for (auto& e : arr)
    if (e.is_table() && e.as_table().count("name") && e.as_table().at("name").is_string() &&
        e.as_table().at("name").as_string().str == seg)
      hit = &e;
  return hit;
}
}  // namespace

void apply_override(toml::value& root, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) throw InputError("--set " + assignment + ": expected dotted.key=value");
  const std::string key = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  std::vector<std::string> parts;
  std::stringstream ss(key);
  for (std::string s; std::getline(ss, s, '.');) {
    if (s.empty()) throw InputError("--set " + assignment + ": empty key segment");
    parts.push_back(s);
  }
  toml::value* cur = &root;
  std::string walked;  // the key of *cur
  for (std::size_t k = 0; k + 1 < parts.size(); ++k) {
    const std::string& seg = parts[k];
    if (cur->is_table()) {
      auto& t = cur->as_table();
      if (!t.count(seg)) t[seg] = toml::table{};
      cur = &t[seg];
    } else if (cur->is_array()) {
      toml::value* hit = array_element(cur->as_array(), seg);
      if (!hit) throw InputError("--set " + assignment + ": no element '" + seg + "' in '" + walked + "'");
      cur = hit;
    } else {
      throw InputError("--set " + assignment + ": '" + walked + "' is not a table");
    }
    walked += (walked.empty() ? "" : ".") + seg;
  }
  if (!cur->is_table())
    throw InputError("--set " + assignment + ": the parent of '" + parts.back() + "' is not a table");
  cur->as_table()[parts.back()] = parse_override_value(key, text);
}

void require_dimension(TableReader& t, const std::string& path) {
  const long dimension = t.integer("dimension", 2, 3, 2);
  if (dimension != dim) throw OtherDimension(path, static_cast<int>(dimension));
}

}  // namespace gransph::io
