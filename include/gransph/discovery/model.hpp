#pragma once
// The model of an experiment, built once: its case read and checked once (and once for each of
// the other loadings), then evaluated for values of the law's parameters by setting them on the
// typed material and running the material-point driver (PointModel) or the SPH run read at its
// impedance faces (SphModel). No case text is written or parsed per evaluation.
#include <map>
#include <string>
#include <variant>
#include <vector>

#include "gransph/discovery/measurements.hpp"
#include "gransph/io/case_file.hpp"
#include "gransph/solver/table.hpp"

namespace gransph::discovery {

/// Values of law parameters by name (the material table's keys), overriding the case's.
using Values = std::map<std::string, double>;

/// The point tier: the experiment's material-point case with its `set` overrides.
class PointModel {
 public:
  /// Reads the case (throws InputError when its material is not the experiment's `material`),
  /// and makes the other loadings' cases: the experiment's [[loadings]], each read with its
  /// overrides, else the last segment held, repeated ten times faster, reversed.
  explicit PointModel(const Experiment& e);
  const materials::Material& material() const { return cases_.front().material; }
  const std::vector<std::string>& loading_names() const { return loading_names_; }
  /// The driver's table with the law's parameters at `v` (the case's elsewhere) under loading
  /// k (-1: the experiment's own).
  solver::Table evaluate(const Values& v, int k) const;

 private:
  std::string experiment_path_;
  std::vector<io::PointCase> cases_;  ///< [0] the experiment's, [k + 1] loading k
  std::vector<std::string> loading_names_;
};

/// The SPH tier: the experiment's SPH case with its `set` overrides, read at its impedance faces.
class SphModel {
 public:
  /// Reads the case (throws InputError when it has no material named the experiment's
  /// `material`) and each of the experiment's [[loadings]] with its overrides.
  explicit SphModel(const Experiment& e);
  const materials::Material& material() const { return cases_.front().materials[material_]; }
  const std::vector<std::string>& loading_names() const { return loading_names_; }
  /// solver::face_table of the case with the material's parameters at `v` under loading k
  /// (-1: the experiment's own).
  solver::Table evaluate(const Values& v, int k) const;

 private:
  std::string experiment_path_;
  std::vector<io::Case> cases_;  ///< [0] the experiment's, [k + 1] loading k
  std::size_t material_ = 0;     ///< the experiment's material in each case's `materials`
  std::vector<std::string> loading_names_;
};

using Model = std::variant<PointModel, SphModel>;

/// The experiment's model, by its tier.
Model make_model(const Experiment& e);

/// The law parameter `name` of the material as the case file reads it (the material table's
/// key); throws InputError naming `where` when the law has no such parameter.
double law_parameter(const materials::Material& m, const std::string& name, const std::string& where);

}  // namespace gransph::discovery
