#pragma once
// The misfit between an experiment's data and its simulation: the model evaluated
// for named values of the law's parameters, the residuals whitened by the data's covariance,
// and the time windows they are tested in. Point tier: the experiment's material-point case,
// driven by the same update the SPH loop calls. SPH tier: the experiment's SPH case run in
// memory and read at its impedance faces (a plate impact's probes).
#include <Eigen/Dense>
#include <atomic>
#include <map>
#include <string>
#include <vector>

#include "gransph/discovery/measurements.hpp"
#include "gransph/discovery/model.hpp"
#include "gransph/solver/table.hpp"

namespace gransph::discovery {

/// "name = value, ..." (%g): Values in a table or a log line.
std::string describe(const Values& v);

class Problem {
 public:
  /// Builds the experiment's model (its case read once) and checks that every channel's
  /// quantity exists and that the simulation covers every measurement time.
  Problem(Experiment e, Dataset d);

  const Experiment& experiment() const { return e_; }
  const Dataset& data() const { return d_; }
  const std::string& law() const { return law_; }  ///< model name of the case's law
  /// The experiment's material as the case and the experiment's `set` make it (every model run
  /// starts from it).
  const materials::Material& material() const;
  /// The case's value of a law parameter: the material above, before any fitted value.
  double case_value(const std::string& name) const;

  /// The model at the data's times, per channel (one model evaluation).
  std::vector<std::vector<double>> predict(const Values& v) const;
  /// The loadings other than the experiment's that can separate two alternatives: the
  /// experiment's [[loadings]], or for the point tier by default a hold, a tenfold rate jump and
  /// a reversal of the last segment.
  const std::vector<std::string>& loading_names() const;
  /// The model under loading k, per channel: (every output time, value).
  std::vector<std::pair<std::vector<double>, std::vector<double>>> predict_loading(const Values& v,
                                                                                   std::size_t k) const;
  /// Whitened residuals w = L^-1 (y - model), channels concatenated (C = L L^T per channel).
  Eigen::VectorXd whitened(const Values& v) const;
  Eigen::VectorXd whiten(const std::vector<std::vector<double>>& model) const;
  long evaluations() const { return evaluations_.n.load(); }
  std::size_t points() const { return d_.points(); }

  /// The points (offsets into the whitened vector) of each window; every channel is one
  /// window "all:<channel>" when the experiment names none.
  struct WindowPoints {
    Window window;
    std::vector<Eigen::Index> index;
  };
  const std::vector<WindowPoints>& windows() const { return windows_; }
  /// "file:line: channel 'c' at t = ... s (y = ..., sigma = ...)": the data row of point i of
  /// the whitened vector (messages).
  std::string row_of(Eigen::Index i) const;
  /// The offset of each channel's first point in the whitened vector.
  const std::vector<Eigen::Index>& offsets() const { return offsets_; }

 private:
  /// The model's table for values v under loading k (-1: the experiment's own).
  solver::Table table(const Values& v, int k) const;
  Experiment e_;
  Dataset d_;
  Model model_;
  std::string law_;
  std::vector<Eigen::MatrixXd> chol_;  ///< lower Cholesky factor per correlated channel (empty: diagonal)
  std::vector<Eigen::Index> offsets_;
  std::vector<WindowPoints> windows_;
  /// Model runs so far: atomic, as the SPH tier runs a Jacobian's and the scores' evaluations on
  /// threads (a copy takes the count).
  struct Counter {
    std::atomic<long> n{0};
    Counter() = default;
    Counter(const Counter& o) : n(o.n.load()) {}
    Counter& operator=(const Counter& o) {
      n = o.n.load();
      return *this;
    }
  };
  mutable Counter evaluations_;
};

/// The Problem of an experiment TOML: the experiment, its measurements (read for its channels).
Problem load_problem(const std::string& experiment_path);

/// Gaussian noise of the data's sigma (and correlated fraction) added to a model prediction:
/// synthetic measurements for tests and worked examples (std::mt19937_64 seeded with `seed`).
Dataset synthesize(const Problem& p, const Values& truth, unsigned long seed);

}  // namespace gransph::discovery
