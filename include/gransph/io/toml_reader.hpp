#pragma once
// Strict reading of TOML tables (toml11): every value is read through a `TableReader` that knows
// the file, line and dotted key of what it reads, and `finish()` rejects every key that was not
// read. All messages have the form  file:line: key 'a.b.c': what is wrong.
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <toml.hpp>

#include "gransph/core/error.hpp"
#include "gransph/core/types.hpp"

namespace gransph::io {

/// "file:line" of a TOML value.
std::string where(const toml::value& v);

class TableReader {
 public:
  /// `v` must be a table; `path` is its dotted key ("" for the root), used in messages.
  TableReader(const toml::value& v, std::string path);

  bool has(const std::string& key) const;
  const toml::value& raw(const std::string& key);  ///< marks the key as read; throws if missing

  double number(const std::string& key);
  double number(const std::string& key, double fallback);
  /// A number that must be finite and satisfy lo < x (strict) or lo <= x; messages say which.
  double positive(const std::string& key);
  double positive(const std::string& key, double fallback);
  double non_negative(const std::string& key, double fallback);
  /// An integer in lo..hi: the range of the C++ type it goes into, or tighter. A value beyond it
  /// is refused, never wrapped (lattice_symmetry = 2^32 + 1 was read into an int as 1).
  long integer(const std::string& key, long lo, long hi);
  long integer(const std::string& key, long lo, long hi, long fallback);
  bool boolean(const std::string& key, bool fallback);
  std::string string(const std::string& key);
  std::string string(const std::string& key, const std::string& fallback);
  /// A string that names something and may become a file name: 1 to 64 of [A-Za-z0-9_-].
  std::string identifier(const std::string& key);
  /// One of `choices` (methods by name).
  std::string choice(const std::string& key, const std::vector<std::string>& choices);
  std::string choice(const std::string& key, const std::vector<std::string>& choices, const std::string& fallback);
  Vec vec(const std::string& key);
  Vec vec(const std::string& key, const Vec& fallback);
  std::vector<double> numbers(const std::string& key);
  TableReader table(const std::string& key);
  std::optional<TableReader> optional_table(const std::string& key);
  std::vector<TableReader> array_of_tables(const std::string& key);

  /// Throws for the first key of the table that was never read.
  void finish() const;

  /// An error at this table's key `key` (or at the table itself when key is empty).
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
  /// Fails unless d is finite and below the largest double in magnitude.
  void check_finite(double d, const std::string& key) const;
  std::string key_path(const std::string& key) const;
  const toml::value& value() const { return v_; }
  const std::string& path() const { return path_; }

 private:
  double to_number(const toml::value& x, const std::string& key) const;
  const toml::value& v_;
  std::string path_;
  mutable std::set<std::string> used_;
  mutable std::set<std::string> asked_;  ///< every key looked for, present or not (for hints)
};

/// The key `dimension` of the table `t` (2, plane strain, or 3; default 2) of the file `path`:
/// OtherDimension when it is not this program's (the other program runs it: src/app/main.cpp).
/// Case files and the band analysis's setup.toml carry it.
void require_dimension(TableReader& t, const std::string& path);

/// Arrays and inline tables may nest this deep: toml11 parses them recursively, and 10,000
/// levels (a 20 KB file, or a --set value) overflowed the stack.
inline constexpr int kMaxNesting = 64;

/// Throws an InputError "name:line: ..." where `text` (TOML) nests arrays or inline tables
/// deeper than kMaxNesting: brackets and braces are counted outside strings and comments,
/// before toml11 sees the text.
void check_nesting(const std::string& text, const std::string& name);
/// Refuse text that is not valid UTF-8 (TOML is UTF-8; toml11 reads past its buffer on some
/// invalid bytes): InputError "name:line: not valid UTF-8 (byte 0x.. at offset k)".
void check_utf8(const std::string& text, const std::string& name);

/// Parse a TOML file; syntax errors become InputError with toml11's file:line message.
toml::value parse_file(const std::string& path);
/// The same for TOML text; `name` stands for the file in messages.
toml::value parse_text(const std::string& text, const std::string& name);

/// Apply a command-line override "dotted.key=value" (value in TOML syntax; a bare word is taken
/// as a string). Array elements are addressed by index or, for arrays of tables with a `name`
/// key, by that name: --set bodies.left.dx=2e-4.
void apply_override(toml::value& root, const std::string& assignment);

}  // namespace gransph::io
