#include "gransph/discovery/problem.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <random>

#include "gransph/core/error.hpp"
#include "gransph/io/case_file.hpp"
#include "gransph/io/toml_reader.hpp"
#include "gransph/materials/point_driver.hpp"
#include "gransph/solver/point_run.hpp"
#include "gransph/solver/run.hpp"

namespace gransph::discovery {

namespace {

using Segments = std::vector<materials::PathSegment>;

/// The point tier's default loadings: the last segment held, repeated ten times faster, reversed.
const std::vector<std::pair<std::string, Segments (*)(Segments)>>& point_loadings() {
  static const std::vector<std::pair<std::string, Segments (*)(Segments)>> all = {
      {"hold: the last segment held for its own duration (relaxation)",
       [](Segments s) {
         auto h = s.back();
         h.rate = 0.0;
         h.L = Mat3::Zero();
         s.push_back(h);
         return s;
       }},
      {"rate jump: the last segment repeated at 10 times its rate",
       [](Segments s) {
         auto h = s.back();
         h.rate *= 10.0;
         h.L *= 10.0;
         h.duration /= 10.0;
         s.push_back(h);
         return s;
       }},
      {"reversal: the last segment run backwards (unloading)",
       [](Segments s) {
         auto h = s.back();
         h.rate = -h.rate;
         h.L = -h.L;
         s.push_back(h);
         return s;
       }},
  };
  return all;
}

std::string format_value(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  std::string s(buf);
  // A TOML float (an integer-looking value would be read as an integer, which is fine, but
  // "inf"/"nan" are refused here: the fit stays inside finite bounds).
  if (!std::isfinite(x)) throw NumericalError("parameter value " + s + " is not finite");
  return s;
}

}  // namespace

Problem::Problem(Experiment e, Dataset d) : e_(std::move(e)), d_(std::move(d)) {
  if (e_.tier == Tier::point) {
    const auto pc = io::read_point_case(e_.case_path, e_.overrides);
    law_ = pc.material.model_name();
    if (!e_.material.empty() && e_.material != pc.material.name)
      throw InputError(e_.path + ": key 'experiment.material': the case's material is '" + pc.material.name +
                       "', not '" + e_.material + "'");
  } else {
    const auto c = io::read_case(e_.case_path, e_.overrides);
    const auto it = std::find_if(c.materials.begin(), c.materials.end(),
                                 [&](const materials::Material& m) { return m.name == e_.material; });
    if (it == c.materials.end())
      throw InputError(e_.path + ": key 'experiment.material': the case has no material '" + e_.material + "'");
    law_ = it->model_name();
  }
  for (const auto& l : e_.loadings) loading_names_.push_back(l.name);
  if (e_.loadings.empty() && e_.tier == Tier::point)
    for (const auto& l : point_loadings()) loading_names_.push_back(l.first);
  Eigen::Index off = 0;
  for (std::size_t c = 0; c < d_.channels.size(); ++c) {
    const Series& s = d_.channels[c];
    offsets_.push_back(off);
    off += static_cast<Eigen::Index>(s.t.size());
    const auto n = static_cast<Eigen::Index>(s.t.size());
    if (s.correlated > 0) {
      Eigen::MatrixXd C(n, n);
      const double f2 = s.correlated * s.correlated;
      for (Eigen::Index i = 0; i < n; ++i)
        for (Eigen::Index j = 0; j < n; ++j)
          C(i, j) = f2 * s.sigma[static_cast<std::size_t>(i)] * s.sigma[static_cast<std::size_t>(j)] +
                    (i == j ? (1.0 - f2) * s.sigma[static_cast<std::size_t>(i)] * s.sigma[static_cast<std::size_t>(i)] : 0.0);
      chol_.push_back(C.llt().matrixL());
    } else {
      chol_.emplace_back();
    }
  }
  // Windows: the experiment's, each over its channel or all channels; else one per channel.
  std::vector<Window> ws = e_.windows;
  if (ws.empty())
    for (const auto& s : d_.channels) ws.push_back(Window{"all:" + s.channel, "all", s.channel, -1e300, 1e300});
  for (const auto& w : ws) {
    WindowPoints wp{w, {}};
    for (std::size_t c = 0; c < d_.channels.size(); ++c) {
      if (!w.channel.empty() && w.channel != d_.channels[c].channel) continue;
      for (std::size_t i = 0; i < d_.channels[c].t.size(); ++i)
        if (d_.channels[c].t[i] >= w.start && d_.channels[c].t[i] <= w.end)
          wp.index.push_back(offsets_[c] + static_cast<Eigen::Index>(i));
    }
    if (wp.index.empty())
      throw InputError(e_.path + ": window '" + w.name + "' holds no measurement");
    windows_.push_back(std::move(wp));
  }
  // One evaluation now: the quantities exist and the path covers the data.
  predict({});
  evaluations_ = 0;
}

namespace {
/// The override prefix of the experiment's material: "material." in a point case,
/// "materials.<name>." in an SPH one.
std::string material_prefix(const Experiment& e) {
  return e.tier == Tier::point ? "material." : "materials." + e.material + ".";
}
}  // namespace

double Problem::case_value(const std::string& name) const {
  auto m = io::material_numbers(e_.case_path, e_.material);
  // The experiment's own `set` overrides of the material come last, as on every model run.
  const std::string prefix = material_prefix(e_);
  for (const auto& o : e_.overrides) {
    const auto eq = o.find('=');
    if (o.rfind(prefix, 0) != 0 || eq == std::string::npos) continue;
    char* end = nullptr;
    const std::string value = o.substr(eq + 1);
    const double x = std::strtod(value.c_str(), &end);
    if (end != value.c_str() && *end == '\0') m[o.substr(prefix.size(), eq - prefix.size())] = x;
  }
  const auto it = m.find(name);
  if (it == m.end()) throw InputError(e_.case_path + ": the material has no numeric parameter '" + name + "'");
  return it->second;
}

std::vector<std::string> Problem::overrides(const Values& v) const {
  std::vector<std::string> o = e_.overrides;
  const std::string prefix = material_prefix(e_);
  for (const auto& [k, x] : v) o.push_back(prefix + k + "=" + format_value(x));
  return o;
}

solver::Table Problem::table(const Values& v, int k) const {
  ++evaluations_;
  auto o = overrides(v);
  const bool as_overrides = k >= 0 && !e_.loadings.empty(), as_transform = k >= 0 && e_.loadings.empty();
  if (as_overrides) {
    const auto& extra = e_.loadings[static_cast<std::size_t>(k)].overrides;
    o.insert(o.end(), extra.begin(), extra.end());
  }
  if (e_.tier == Tier::sph) return solver::face_table(io::read_case(e_.case_path, o));
  auto pc = io::read_point_case(e_.case_path, o);
  if (as_transform) pc.segments = point_loadings()[static_cast<std::size_t>(k)].second(pc.segments);
  return solver::point_table(pc);
}

std::vector<std::vector<double>> Problem::predict(const Values& v) const {
  const auto tab = table(v, -1);
  std::vector<std::vector<double>> out;
  for (std::size_t c = 0; c < d_.channels.size(); ++c) {
    const Series& s = d_.channels[c];
    const std::size_t q = tab.column(e_.channels[c].quantity);
    if (s.t.front() < tab.rows.front()[0] || s.t.back() > tab.rows.back()[0] * (1 + 1e-12))
      throw InputError(d_.path + ":" + std::to_string(s.lines.back()) + ": channel '" + s.channel +
                       "' has times outside the simulated span [" + std::to_string(tab.rows.front()[0]) + ", " +
                       std::to_string(tab.rows.back()[0]) + "] s");
    std::vector<double> y;
    y.reserve(s.t.size());
    for (const double t : s.t) y.push_back(tab.at(q, t));
    out.push_back(std::move(y));
  }
  return out;
}

std::vector<std::pair<std::vector<double>, std::vector<double>>> Problem::predict_loading(const Values& v,
                                                                                          std::size_t k) const {
  const auto tab = table(v, static_cast<int>(k));
  std::vector<std::pair<std::vector<double>, std::vector<double>>> out;
  for (std::size_t c = 0; c < d_.channels.size(); ++c) {
    const std::size_t q = tab.column(e_.channels[c].quantity);
    std::pair<std::vector<double>, std::vector<double>> series;
    for (const auto& r : tab.rows) {
      series.first.push_back(r[0]);
      series.second.push_back(r[q]);
    }
    out.push_back(std::move(series));
  }
  return out;
}

Eigen::VectorXd Problem::whiten(const std::vector<std::vector<double>>& model) const {
  Eigen::VectorXd w(static_cast<Eigen::Index>(points()));
  for (std::size_t c = 0; c < d_.channels.size(); ++c) {
    const Series& s = d_.channels[c];
    const auto n = static_cast<Eigen::Index>(s.t.size());
    Eigen::VectorXd r(n);
    for (Eigen::Index i = 0; i < n; ++i) r[i] = s.y[static_cast<std::size_t>(i)] - model[c][static_cast<std::size_t>(i)];
    if (chol_[c].size() == 0) {
      for (Eigen::Index i = 0; i < n; ++i) r[i] /= s.sigma[static_cast<std::size_t>(i)];
    } else {
      r = chol_[c].triangularView<Eigen::Lower>().solve(r);
    }
    w.segment(offsets_[c], n) = r;
  }
  return w;
}

Eigen::VectorXd Problem::whitened(const Values& v) const { return whiten(predict(v)); }

Problem load_problem(const std::string& experiment_path) {
  Experiment ex = read_experiment(experiment_path);
  std::vector<std::string> channels;
  for (const auto& c : ex.channels) channels.push_back(c.name);
  Dataset d = read_measurements(ex.data_path, channels);
  return Problem(std::move(ex), std::move(d));
}

std::string describe(const Values& v) {
  std::string out;
  for (const auto& [k, x] : v) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "%s%s = %g", out.empty() ? "" : ", ", k.c_str(), x);
    out += buf;
  }
  return out;
}

Dataset synthesize(const Problem& p, const Values& truth, unsigned long seed) {
  Dataset d = p.data();
  const auto model = p.predict(truth);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> z(0.0, 1.0);
  for (std::size_t c = 0; c < d.channels.size(); ++c) {
    Series& s = d.channels[c];
    const double f = s.correlated, shared = z(rng);
    for (std::size_t i = 0; i < s.t.size(); ++i)
      s.y[i] = model[c][i] + s.sigma[i] * (f * shared + std::sqrt(1.0 - f * f) * z(rng));
  }
  return d;
}

}  // namespace gransph::discovery
