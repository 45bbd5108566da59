#include "gransph/solver/table.hpp"

#include <algorithm>

#include "gransph/core/error.hpp"

namespace gransph::solver {

std::size_t Table::column(const std::string& name) const {
  const auto it = std::find(columns.begin(), columns.end(), name);
  if (it != columns.end()) return static_cast<std::size_t>(it - columns.begin());
  std::string known;
  for (const auto& n : columns) known += (known.empty() ? "" : ", ") + n;
  throw InputError("no model column '" + name + "' (columns: " + known + ")");
}

double Table::at(std::size_t q, double t) const {
  std::size_t lo = 0, hi = rows.size() - 1;
  if (t <= rows[lo][0]) return rows[lo][q];
  if (t >= rows[hi][0]) return rows[hi][q];
  while (hi - lo > 1) {
    const std::size_t mid = (lo + hi) / 2;
    (rows[mid][0] <= t ? lo : hi) = mid;
  }
  const double t0 = rows[lo][0], t1 = rows[hi][0];
  const double a = t1 > t0 ? (t - t0) / (t1 - t0) : 0.0;
  return (1.0 - a) * rows[lo][q] + a * rows[hi][q];
}

}  // namespace gransph::solver
