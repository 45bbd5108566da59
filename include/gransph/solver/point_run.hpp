#pragma once
// `gransph point CASE`: run a material-point case and write its CSV.
#include <string>
#include <vector>

#include "gransph/io/case_file.hpp"
#include "gransph/solver/table.hpp"

namespace gransph::solver {

/// Drive the case's law along its path (no file written): the columns of the CSV below.
Table point_table(const io::PointCase& c);

/// Drive the case's law along its path and write `csv_path` (header row; columns time, sxx, syy,
/// szz, sxy, pressure (compression positive), tau_bar = sqrt(S:S/2), the shared state columns
/// (every law's `point_columns`, today Anand-Gu's eta, mu, gamma1, gamma2, phi1, phi2,
/// active_set; nan for a law without them), density, energy, then the law's other state
/// variables). Returns the number of rows.
long run_point(const io::PointCase& c, const std::string& csv_path);

}  // namespace gransph::solver
