#include "gransph/discovery/problem.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "gransph/core/error.hpp"

namespace gransph::discovery {

Problem::Problem(Experiment e, Dataset d) : e_(std::move(e)), d_(std::move(d)), model_(make_model(e_)) {
  law_ = material().model_name();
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
          C(i, j) =
              f2 * s.sigma[static_cast<std::size_t>(i)] * s.sigma[static_cast<std::size_t>(j)] +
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
    if (wp.index.empty()) throw InputError(e_.path + ": window '" + w.name + "' holds no measurement");
    windows_.push_back(std::move(wp));
  }
  // One evaluation now: the quantities exist and the path covers the data; and every whitened
  // residual squares to a finite number (a sigma of 1e-150 passes the reader, whose 1/sigma^2 is
  // finite, but a residual of 1 MPa over it squares to 1e312: chi2 inf, p nan, "consistent").
  // Invalid data, named by their row; a model value that is not finite is the model's (detect()).
  const auto model = predict({});
  const Eigen::VectorXd w = whiten(model);
  bool model_finite = true;
  for (const auto& c : model)
    for (const double x : c) model_finite = model_finite && std::isfinite(x);
  if (model_finite && !std::isfinite(w.squaredNorm()))
    for (Eigen::Index i = 0; i < w.size(); ++i)
      if (!std::isfinite(w[i] * w[i]) || !std::isfinite(w.head(i + 1).squaredNorm())) {
        char b[40];
        std::snprintf(b, sizeof b, "%.6g", w[i]);
        throw InputError(row_of(i) + ": invalid data: column 'sigma' is too small for the residual y - model " +
                         "(the whitened residual " + b + " makes chi2 not finite): no statistic can judge it");
      }
  evaluations_.n = 0;
}

std::string Problem::row_of(Eigen::Index i) const {
  for (std::size_t c = d_.channels.size(); c-- > 0;)
    if (i >= offsets_[c]) {
      const Series& s = d_.channels[c];
      const auto k = static_cast<std::size_t>(i - offsets_[c]);
      char b[160];
      std::snprintf(b, sizeof b, ": channel '%s' at t = %.6g s (y = %.6g, sigma = %.6g)", s.channel.c_str(), s.t[k],
                    s.y[k], s.sigma[k]);
      return d_.path + ":" + std::to_string(s.lines[k]) + b;
    }
  return d_.path;
}

const materials::Material& Problem::material() const {
  return std::visit([](const auto& m) -> const materials::Material& { return m.material(); }, model_);
}

const std::vector<std::string>& Problem::loading_names() const {
  return std::visit([](const auto& m) -> const std::vector<std::string>& { return m.loading_names(); }, model_);
}

double Problem::case_value(const std::string& name) const { return law_parameter(material(), name, e_.case_path); }

solver::Table Problem::table(const Values& v, int k) const {
  ++evaluations_.n;
  return std::visit([&](const auto& m) { return m.evaluate(v, k); }, model_);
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
    for (Eigen::Index i = 0; i < n; ++i)
      r[i] = s.y[static_cast<std::size_t>(i)] - model[c][static_cast<std::size_t>(i)];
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
