#pragma once
// Measured data and the experiment that produced it: a CSV of channel,t,y,sigma
// (optionally a per-channel fully correlated fraction of sigma) and a TOML naming the case file
// that simulates the experiment, the model quantity each channel compares with, the time windows
// (phases) the misfit is tested in, the parameters always fitted and the candidate effects.
// Everything is validated here; messages name the file, line and column or key.
#include <string>
#include <vector>

namespace gransph::discovery {

/// One measured channel: strictly increasing times, values and their standard deviations.
struct Series {
  std::string channel;
  std::vector<double> t, y, sigma;  ///< s, the quantity's SI unit, same unit (> 0)
  /// Fraction of sigma fully correlated over the channel (a calibration error): the channel's
  /// covariance is (1 - f^2) diag(sigma^2) + f^2 sigma sigma^T. 0: independent points.
  double correlated = 0.0;
  std::vector<int> lines;  ///< the CSV line of each point (messages)
};

struct Dataset {
  std::string path;
  std::vector<Series> channels;  ///< in the experiment's channel order
  std::size_t points() const;
};

/// Read a measurement CSV. Header: channel,t,y,sigma[,correlated]. Every channel of `channels`
/// must appear, no other; rows of a channel in increasing time; sigma > 0; values finite;
/// correlated in [0, 1) and the same on every row of its channel. Throws InputError
/// "file:line: column 'c': what".
Dataset read_measurements(const std::string& path, const std::vector<std::string>& channels);
/// Write a dataset in the same format (atomically).
void write_measurements(const std::string& path, const Dataset& d);

enum class Scale { linear, log };

/// A parameter of the law the analysis may fit: its name in the material's table, its bounds,
/// and whether it is searched on a linear or a logarithmic scale.
struct FitParameter {
  std::string name;
  double lower = 0.0, upper = 0.0;
  Scale scale = Scale::linear;
};

struct ChannelSpec {
  std::string name;  ///< the CSV's channel
  /// The model column it compares with: point tier, a column of the point driver ("sxy",
  /// "pressure", ...); SPH tier, an impedance face's reading ("rear_anvil.shear_velocity").
  std::string quantity;
};

/// A loading other than the experiment's, given as case overrides: the workflow runs the
/// alternatives of an ambiguous pair on each and reports the one that separates them best.
struct Loading {
  std::string name;                    ///< what it is, e.g. "flyer at 290 m/s"
  std::vector<std::string> overrides;  ///< "dotted.key=value", as --set
};

struct Window {
  std::string name, phase;        ///< e.g. "shear", phase "shear"
  std::string channel;            ///< "" : every channel
  double start = 0.0, end = 0.0;  ///< s, [start, end]
};

/// The kind of model an experiment is simulated with (`tier` in the experiment file).
enum class Tier {
  point,  ///< "point": a material-point case (gransph point)
  sph,    ///< "sph": an SPH case (gransph run) read at its impedance faces (solver::face_table)
};

struct Experiment {
  std::string path;       ///< the experiment TOML
  std::string case_path;  ///< the case it simulates (relative paths resolved against `path`)
  std::string data_path;  ///< the measurement CSV
  Tier tier = Tier::point;
  std::string material;                ///< the material whose law carries the candidate effects (SPH: required)
  std::vector<std::string> overrides;  ///< `set`: applied to the case on every evaluation
  std::vector<Loading> loadings;       ///< default (point tier): hold, rate jump, reversal
  /// Finite-difference step of the sensitivities on the unit scale of a parameter's range
  /// (default 1e-6 point, 1e-4 SPH: the SPH model's round-off is larger).
  double derivative_step = 1e-6;
  std::vector<ChannelSpec> channels;
  std::vector<Window> windows;
  std::vector<FitParameter> baseline;   ///< always fitted
  std::vector<std::string> candidates;  ///< effect names (default: every effect of the law)
  int starts = 3;                       ///< fit starts (the current values, then a Halton sequence)
  int max_iterations = 4;               ///< effects added at most
  long budget = 20000;                  ///< model evaluations at most
  double significance = 0.01;           ///< of every test (windows after Holm's correction)
};

/// Read and validate an experiment TOML (not its data: read_measurements does that).
Experiment read_experiment(const std::string& path);

}  // namespace gransph::discovery
