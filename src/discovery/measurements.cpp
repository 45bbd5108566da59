#include "gransph/discovery/measurements.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>

#include "gransph/core/error.hpp"
#include "gransph/io/files.hpp"
#include "gransph/io/toml_reader.hpp"

namespace gransph::discovery {

std::size_t Dataset::points() const {
  std::size_t n = 0;
  for (const auto& s : channels) n += s.t.size();
  return n;
}

namespace {

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) {
    const auto a = cell.find_first_not_of(" \t\r"), b = cell.find_last_not_of(" \t\r");
    out.push_back(a == std::string::npos ? "" : cell.substr(a, b - a + 1));
  }
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

}  // namespace

Dataset read_measurements(const std::string& path, const std::vector<std::string>& channels) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot read the measurement file");
  auto fail = [&](int line, const std::string& column, const std::string& what) -> void {
    throw InputError(path + ":" + std::to_string(line) + ": " +
                     (column.empty() ? std::string() : "column '" + column + "': ") + what);
  };
  Dataset d;
  d.path = path;
  for (const auto& c : channels) d.channels.push_back(Series{c, {}, {}, {}, 0.0, {}});
  std::string line;
  int no = 0;
  std::vector<std::string> header;
  std::vector<bool> seen_correlated(channels.size(), false);
  while (std::getline(in, line)) {
    ++no;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[line.find_first_not_of(" \t")] == '#') continue;
    const auto cells = split_csv(line);
    if (header.empty()) {
      header = cells;
      const std::vector<std::string> need{"channel", "t", "y", "sigma"};
      const bool ok = (header.size() == 4 || (header.size() == 5 && header[4] == "correlated")) &&
                      std::equal(need.begin(), need.end(), header.begin());
      if (!ok) fail(no, "", "expected the header channel,t,y,sigma[,correlated], got '" + line + "'");
      continue;
    }
    if (cells.size() != header.size())
      fail(no, "", "expected " + std::to_string(header.size()) + " columns, got " + std::to_string(cells.size()));
    const auto it = std::find(channels.begin(), channels.end(), cells[0]);
    if (it == channels.end()) {
      std::string known;
      for (const auto& c : channels) known += (known.empty() ? "" : ", ") + c;
      fail(no, "channel", "unknown channel '" + cells[0] + "' (the experiment's channels: " + known + ")");
    }
    Series& s = d.channels[static_cast<std::size_t>(it - channels.begin())];
    double v[4] = {0, 0, 0, 0};
    for (std::size_t k = 1; k < cells.size(); ++k) {
      if (cells[k].empty()) fail(no, header[k], "missing value");
      std::size_t used = 0;
      double x = 0;
      try {
        x = std::stod(cells[k], &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != cells[k].size()) fail(no, header[k], "not a number: '" + cells[k] + "'");
      if (!std::isfinite(x)) fail(no, header[k], "must be finite, got " + cells[k]);
      v[k - 1] = x;
    }
    if (!(v[2] > 0)) fail(no, "sigma", "must be > 0, got " + cells[3]);
    // The misfit weighs a residual by 1/sigma^2: where that overflows (sigma = 1e-300) chi2 was
    // infinite, its p-value nan, and the outcome "consistent".
    if (!std::isfinite(1.0 / (v[2] * v[2])))
      fail(no, "sigma", "must be at least 1.5e-154 (1/sigma^2 overflows: an infinite misfit), got " + cells[3]);
    if (header.size() == 5) {
      if (!(v[3] >= 0 && v[3] < 1)) fail(no, "correlated", "must be in [0, 1), got " + cells[4]);
      const auto ci = static_cast<std::size_t>(it - channels.begin());
      if (seen_correlated[ci] && v[3] != s.correlated)
        fail(no, "correlated", "differs from the channel's earlier rows (one fraction per channel)");
      s.correlated = v[3];
      seen_correlated[ci] = true;
    }
    if (!s.t.empty() && !(v[0] > s.t.back()))
      fail(
          no, "t",
          "times of channel '" + s.channel + "' must increase (line " + std::to_string(s.lines.back()) + " has t = " +
              [&] {
                std::ostringstream o;
                o << std::setprecision(12) << s.t.back();
                return o.str();
              }() +
              " s)");
    s.t.push_back(v[0]);
    s.y.push_back(v[1]);
    s.sigma.push_back(v[2]);
    s.lines.push_back(no);
  }
  if (header.empty()) fail(no, "", "empty file (expected the header channel,t,y,sigma[,correlated])");
  for (const auto& s : d.channels)
    if (s.t.empty()) fail(no, "channel", "no rows for the experiment's channel '" + s.channel + "'");
  return d;
}

void write_measurements(const std::string& path, const Dataset& d) {
  std::ostringstream out;
  bool correlated = false;
  for (const auto& s : d.channels) correlated = correlated || s.correlated > 0;
  out << "channel,t,y,sigma" << (correlated ? ",correlated" : "") << '\n' << std::setprecision(17);
  for (const auto& s : d.channels)
    for (std::size_t i = 0; i < s.t.size(); ++i) {
      out << s.channel << ',' << s.t[i] << ',' << s.y[i] << ',' << s.sigma[i];
      if (correlated) out << ',' << s.correlated;
      out << '\n';
    }
  io::write_atomically(path, out.str());
}

namespace {

/// The experiment file over its `experiment.base` (an experiment it varies, read the same way):
/// the keys of [experiment] one by one, every other top-level key ([[channels]], [[windows]],
/// [[baseline]], [[loadings]]) whole. Values keep the file and line they were written at.
toml::value with_base(const std::string& path, int depth) {
  toml::value root = io::parse_file(path);
  if (!root.is_table() || !root.contains("experiment") || !root.at("experiment").is_table() ||
      !root.at("experiment").contains("base"))
    return root;
  const toml::value& b = root.at("experiment").at("base");
  const std::string at = io::where(b) + ": key 'experiment.base': ";
  if (!b.is_string()) throw InputError(at + "must be a string (the path of the experiment this one varies)");
  if (depth >= 8) throw InputError(at + "bases nest deeper than 8 (a cycle?)");
  const auto base = (std::filesystem::path(path).parent_path() / b.as_string().str).lexically_normal().string();
  if (!std::filesystem::exists(base)) throw InputError(at + "file " + base + " does not exist");
  if (!std::filesystem::is_regular_file(base))
    throw InputError(at + base + " is not a file (a directory?), not an experiment");
  toml::value merged = with_base(base, depth + 1);
  if (!merged.is_table() || !merged.contains("experiment") || !merged.at("experiment").is_table())
    throw InputError(at + base + " has no [experiment] table");
  for (const auto& [k, v] : root.as_table()) {
    if (k != "experiment") {
      merged.as_table()[k] = v;
      continue;
    }
    auto& into = merged.as_table()["experiment"].as_table();
    for (const auto& [ek, ev] : v.as_table())
      if (ek != "base") into[ek] = ev;
  }
  return merged;
}

}  // namespace

Experiment read_experiment(const std::string& path) {
  const toml::value root = with_base(path, 0);
  io::TableReader top(root, "");
  Experiment e;
  e.path = path;
  // A path is relative to the file it is written in (this one or its base).
  auto resolve = [](const toml::value& v) {
    const std::string p = v.as_string().str;
    const auto dir = std::filesystem::path(v.location().file_name()).parent_path();
    return std::filesystem::path(p).is_absolute() ? p : (dir / p).lexically_normal().string();
  };
  auto ex = top.table("experiment");
  ex.string("case");  // both checked to be strings here, then resolved by the file they are in
  ex.string("data");
  e.case_path = resolve(ex.raw("case"));
  e.data_path = resolve(ex.raw("data"));
  e.tier = ex.choice("tier", {"point", "sph"}, "point") == "sph" ? Tier::sph : Tier::point;
  e.material = ex.string("material", "");
  if (e.tier == Tier::sph && e.material.empty())
    ex.fail("material", "the sph tier needs the material that carries the effects");
  auto strings = [](io::TableReader& t, const std::string& key) {
    std::vector<std::string> out;
    if (!t.has(key)) return out;
    const auto& v = t.raw(key);
    if (!v.is_array()) t.fail(key, "must be an array of \"dotted.key=value\" strings");
    for (const auto& x : v.as_array()) {
      if (!x.is_string() || x.as_string().str.find('=') == std::string::npos)
        t.fail(key, "must be an array of \"dotted.key=value\" strings");
      out.push_back(x.as_string().str);
    }
    return out;
  };
  e.overrides = strings(ex, "set");
  e.derivative_step = ex.positive("derivative_step", e.tier == Tier::sph ? 1e-4 : 1e-6);
  if (!(e.derivative_step < 0.1)) ex.fail("derivative_step", "must be < 0.1 (a step on the unit scale of a range)");
  constexpr long kIntMax = std::numeric_limits<int>::max();
  e.starts = static_cast<int>(ex.integer("starts", 1, kIntMax, 3));
  e.max_iterations = static_cast<int>(ex.integer("max_iterations", 0, kIntMax, 4));
  e.budget = ex.integer("budget", 1, std::numeric_limits<long>::max(), 20000);
  e.significance = ex.positive("significance", 0.01);
  if (!(e.significance < 0.5)) ex.fail("significance", "must be < 0.5");
  if (ex.has("candidates"))
    for (const auto& v : ex.raw("candidates").as_array()) e.candidates.push_back(v.as_string());
  ex.finish();
  if (!std::filesystem::exists(e.case_path)) top.fail("experiment", "case file " + e.case_path + " does not exist");

  for (auto& c : top.array_of_tables("channels")) {
    ChannelSpec s{c.string("name"), c.string("quantity")};
    for (const auto& o : e.channels)
      if (o.name == s.name) c.fail("name", "channel '" + s.name + "' given twice");
    e.channels.push_back(s);
    c.finish();
  }
  if (e.channels.empty()) top.fail("channels", "at least one [[channels]] is needed");
  if (top.has("windows"))
    for (auto& w : top.array_of_tables("windows")) {
      Window x{w.string("name"), w.string("phase", ""), w.string("channel", ""), w.number("start"), w.number("end")};
      if (x.phase.empty()) x.phase = x.name;
      if (!(x.end > x.start)) w.fail("end", "must be > start");
      if (!x.channel.empty() &&
          std::none_of(e.channels.begin(), e.channels.end(), [&](const ChannelSpec& c) { return c.name == x.channel; }))
        w.fail("channel", "unknown channel '" + x.channel + "'");
      e.windows.push_back(x);
      w.finish();
    }
  if (top.has("baseline"))
    for (auto& b : top.array_of_tables("baseline")) {
      FitParameter f{b.string("name"), b.number("lower"), b.number("upper"),
                     b.choice("scale", {"linear", "log"}, "linear") == "log" ? Scale::log : Scale::linear};
      if (!(f.upper > f.lower)) b.fail("upper", "must be > lower");
      if (f.scale == Scale::log && !(f.lower > 0)) b.fail("lower", "must be > 0 on a log scale");
      e.baseline.push_back(f);
      b.finish();
    }
  if (top.has("loadings"))
    for (auto& l : top.array_of_tables("loadings")) {
      Loading x{l.string("name"), strings(l, "set")};
      if (x.overrides.empty()) l.fail("set", "a loading needs at least one override");
      e.loadings.push_back(x);
      l.finish();
    }
  top.finish();
  return e;
}

}  // namespace gransph::discovery
