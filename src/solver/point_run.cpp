#include "gransph/solver/point_run.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <type_traits>
#include <utility>
#include <variant>

#include "gransph/core/error.hpp"
#include "gransph/core/tensor.hpp"
#include "gransph/io/csv.hpp"
#include "gransph/io/files.hpp"

namespace gransph::solver {

namespace {

/// The shared state columns of every point CSV, whatever its law: each law's `point_columns`,
/// over materials::Law's alternatives in order, each name once.
const std::vector<std::string>& shared_columns() {
  static const std::vector<std::string> all = [] {
    std::vector<std::string> out;
    const auto add = [&]<class Law>(std::type_identity<Law>) {
      if constexpr (requires { Law::point_columns; })
        for (const auto n : Law::point_columns)
          if (std::find(out.begin(), out.end(), n) == out.end()) out.emplace_back(n);
    };
    [&]<std::size_t... I>(std::index_sequence<I...>) {
      (add(std::type_identity<std::variant_alternative_t<I, materials::Law>>{}), ...);
    }
    (std::make_index_sequence<std::variant_size_v<materials::Law>>{});
    return out;
  }();
  return all;
}

}  // namespace

Table point_table(const io::PointCase& c) {
  const auto& shared = shared_columns();
  return std::visit(
      [&](const auto& law) {
        using Law = std::decay_t<decltype(law)>;
        typename Law::State s0;
        if constexpr (requires { law.initial_state(); }) s0 = law.initial_state();
        s0.stress = c.initial_stress;
        std::vector<std::string> names;
        if constexpr (requires { Law::state_names; })
          for (const auto n : Law::state_names) names.emplace_back(n);
        const double e0 = law.stored_energy(s0) / c.density;
        const auto rows = materials::drive(law, s0, c.density, e0, c.segments, c.settings);

        Table t;
        t.columns = {"time", "sxx", "syy", "szz", "sxy", "pressure", "tau_bar"};
        t.columns.insert(t.columns.end(), shared.begin(), shared.end());
        t.columns.emplace_back("density");
        t.columns.emplace_back("energy");
        // Where each shared column is in the law's state (-1: the law has none), then the law's
        // other state variables.
        std::vector<long> from;
        for (const auto& g : shared) {
          const auto it = std::find(names.begin(), names.end(), g);
          from.push_back(it == names.end() ? -1 : static_cast<long>(it - names.begin()));
        }
        std::vector<std::size_t> extra;
        for (std::size_t k = 0; k < names.size(); ++k)
          if (std::find(shared.begin(), shared.end(), names[k]) == shared.end()) {
            t.columns.push_back(names[k]);
            extra.push_back(k);
          }
        const double nan = std::numeric_limits<double>::quiet_NaN();
        for (const auto& r : rows) {
          const Mat3 S = deviator(r.stress);
          std::vector<double> row{r.time,
                                  r.stress(0, 0),
                                  r.stress(1, 1),
                                  r.stress(2, 2),
                                  r.stress(0, 1),
                                  pressure(r.stress),
                                  std::sqrt(0.5 * ddot(S, S))};
          for (const long k : from) row.push_back(k < 0 ? nan : r.state[static_cast<std::size_t>(k)]);
          row.push_back(r.density);
          row.push_back(r.energy);
          for (const auto k : extra) row.push_back(r.state[k]);
          t.rows.push_back(std::move(row));
        }
        return t;
      },
      c.material.law);
}

long run_point(const io::PointCase& c, const std::string& csv_path) {
  const Table t = point_table(c);
  std::string out = io::csv_header(t.columns);
  for (const auto& row : t.rows) {
    io::CsvRow r(12);
    for (const double x : row) r.cell(x);
    out += r.str();
  }
  io::write_atomically(csv_path, out);
  return static_cast<long>(t.rows.size());
}

}  // namespace gransph::solver
