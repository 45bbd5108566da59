#pragma once
// A model's output as a table: named columns, one row per output time (column "time" first).
// The material-point driver (point_run.hpp) and the in-memory SPH run (run.hpp, face_table)
// both give one; the discrepancy workflow reads either by column name.
#include <string>
#include <vector>

namespace gransph::solver {

struct Table {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;  ///< rows[i][0] is the time, increasing
  /// The index of a column; throws InputError naming the known columns if there is none.
  std::size_t column(const std::string& name) const;
  /// Column q linearly interpolated at time t (clamped to the table's span).
  double at(std::size_t q, double t) const;
};

}  // namespace gransph::solver
