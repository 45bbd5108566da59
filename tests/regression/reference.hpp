#pragma once
// Stored reference curves (tests/reference/*.csv, described in tests/reference/README.md): the
// file's header names the command that produced it and a tolerance per column; the test runs
// the same command and compares every sample, |got - stored| <= abs + rel |stored|. On failure
// it prints the first differing samples (the row's first column, usually time; the column; the
// stored and the new value; the tolerance).
#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "shell.hpp"

namespace gransph::testing {

struct Tolerance {
  double rel = 0.0, abs = 0.0;
};

struct Curve {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
};

struct Reference {
  std::map<std::string, std::string> header;   ///< "# key: value" lines (tolerance aside)
  std::map<std::string, Tolerance> tolerance;  ///< "# tolerance: COLUMN rel=R abs=A"
  Curve curve;
};

inline std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::stringstream s(line);
  std::string item;
  while (std::getline(s, item, sep)) out.push_back(item);
  return out;
}

inline double number(const std::string& s) {
  if (s == "nan") return std::nan("");
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  REQUIRE_MESSAGE((end != s.c_str() && *end == '\0'), "not a number: '" << s << "'");
  return v;
}

/// A CSV curve: lines starting with '#' are skipped (and handed to on_comment), the first other
/// line names the columns, every later one is a row of numbers.
template <class F>
Curve read_curve(const std::filesystem::path& p, F&& on_comment) {
  std::ifstream in(p);
  REQUIRE_MESSAGE(in.good(), "cannot read " << p.string());
  Curve c;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    if (line[0] == '#') {
      on_comment(line);
      continue;
    }
    if (c.columns.empty()) {
      c.columns = split(line, ',');
      continue;
    }
    std::vector<double> row;
    for (const auto& f : split(line, ',')) row.push_back(number(f));
    REQUIRE_MESSAGE(row.size() == c.columns.size(),
                    p.string() << ": a row of " << row.size() << " values under " << c.columns.size() << " columns");
    c.rows.push_back(std::move(row));
  }
  return c;
}

inline Reference read_reference(const std::filesystem::path& p) {
  Reference r;
  r.curve = read_curve(p, [&](const std::string& line) {
    const auto colon = line.find(':');
    if (colon == std::string::npos) return;
    const std::string key = line.substr(2, colon - 2), value = line.substr(colon + 2);
    if (key != "tolerance") {
      r.header[key] += value;
      return;
    }
    std::stringstream s(value);
    std::string column, rel, abs;
    s >> column >> rel >> abs;
    REQUIRE_MESSAGE((rel.rfind("rel=", 0) == 0 && abs.rfind("abs=", 0) == 0),
                    p.string() << ": bad tolerance line '" << line << "'");
    r.tolerance[column] = {number(rel.substr(4)), number(abs.substr(4))};
  });
  for (const char* key : {"command", "file"})
    REQUIRE_MESSAGE(r.header.count(key), p.string() << " has no '# " << key << ":' line");
  for (const auto& c : r.curve.columns)
    REQUIRE_MESSAGE(r.tolerance.count(c), p.string() << " states no tolerance for " << c);
  return r;
}

/// The command with {gransph}, {source} and {out} replaced.
inline std::string expand(std::string cmd, const std::string& out) {
  const std::map<std::string, std::string> with{{"{gransph}", bin()}, {"{source}", src()}, {"{out}", out}};
  for (const auto& [key, value] : with)
    for (std::size_t at = cmd.find(key); at != std::string::npos; at = cmd.find(key, at + value.size()))
      cmd.replace(at, key.size(), value);
  return cmd;
}

/// Run tests/reference/<name>.csv's command into a fresh directory and compare its curve.
inline void check_reference(const std::string& name) {
  const auto ref = read_reference(std::filesystem::path(src()) / "tests" / "reference" / (name + ".csv"));
  const auto out = std::filesystem::temp_directory_path() / ("gransph_reference_" + name);
  std::filesystem::remove_all(out);
  std::filesystem::create_directories(out);
  const std::string cmd = expand(ref.header.at("command"), out.string());
  const auto r = sh(cmd);
  CAPTURE(cmd);
  CAPTURE(r.out);
  REQUIRE(r.code == 0);
  const Curve got = read_curve(out / ref.header.at("file"), [](const std::string&) {});

  // The stored columns, found by name in the new file.
  std::vector<std::size_t> at;
  for (const auto& c : ref.curve.columns) {
    std::size_t k = 0;
    while (k < got.columns.size() && got.columns[k] != c) ++k;
    REQUIRE_MESSAGE(k < got.columns.size(), ref.header.at("file") << " has no column " << c);
    at.push_back(k);
  }
  CHECK_MESSAGE(got.rows.size() == ref.curve.rows.size(),
                name << ": " << got.rows.size() << " rows, the reference has " << ref.curve.rows.size());
  std::ostringstream report;
  report.precision(12);
  long failures = 0, samples = 0;
  double worst = 0;  // the largest |got - stored| / tolerance
  const std::size_t n = std::min(got.rows.size(), ref.curve.rows.size());
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t k = 0; k < at.size(); ++k) {
      const double stored = ref.curve.rows[i][k], value = got.rows[i][at[k]];
      const auto& t = ref.tolerance.at(ref.curve.columns[k]);
      const double allowed = t.abs + t.rel * std::abs(stored);
      ++samples;
      const bool same_nan = std::isnan(stored) && std::isnan(value);
      const double diff = std::abs(value - stored);
      if (!same_nan && allowed > 0) worst = std::max(worst, diff / allowed);
      if (same_nan || diff <= allowed) continue;
      if (++failures <= 10)
        report << "  " << ref.curve.columns[0] << " " << ref.curve.rows[i][0] << ", " << ref.curve.columns[k]
               << ": stored " << stored << ", got " << value << ", tolerance " << allowed << " (rel " << t.rel
               << ", abs " << t.abs << ")\n";
    }
  MESSAGE(name << ": " << samples << " samples compared, " << failures << " outside the tolerance; largest difference "
               << worst << " of the tolerance");
  CHECK_MESSAGE(failures == 0, name << ": " << failures << " samples differ from tests/reference/" << name
                                    << ".csv, the first:\n"
                                    << report.str());
  std::filesystem::remove_all(out);
}

}  // namespace gransph::testing
