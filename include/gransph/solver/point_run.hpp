#pragma once
// `gransph point CASE`: run a material-point case and write its CSV.
#include <string>
#include <vector>

#include "gransph/io/case_file.hpp"

namespace gransph::solver {

/// The driver's output as a table: column names (as in the CSV below) and one row per output.
struct PointTable {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  /// The index of a column; throws InputError naming the known columns if there is none.
  std::size_t column(const std::string& name) const;
};

/// Drive the case's law along its path (no file written).
PointTable point_table(const io::PointCase& c);

/// Drive the case's law along its path and write `csv_path` (header row; columns time, sxx, syy,
/// szz, sxy, pressure (compression positive), tau_bar = sqrt(S:S/2), eta, mu, gamma1, gamma2,
/// phi1, phi2, active_set, density, energy, then the law's other state variables; a column the
/// law does not have holds nan). Returns the number of rows.
long run_point(const io::PointCase& c, const std::string& csv_path);

}  // namespace gransph::solver
