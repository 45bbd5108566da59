#include "gransph/solver/point_run.hpp"

#include <algorithm>
#include <array>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>

#include "gransph/core/tensor.hpp"
#include "gransph/io/vtk_writer.hpp"

namespace gransph::solver {

long run_point(const io::PointCase& c, const std::string& csv_path) {
  static constexpr std::array<std::string_view, 7> granular{"eta", "mu", "gamma1", "gamma2", "phi1", "phi2", "active_set"};
  return std::visit(
      [&](const auto& law) -> long {
        using Law = std::decay_t<decltype(law)>;
        typename Law::State s0;
        if constexpr (requires { law.initial_state(); }) s0 = law.initial_state();
        s0.stress = c.initial_stress;
        std::vector<std::string> names;
        if constexpr (requires { Law::state_names; })
          for (const auto n : Law::state_names) names.emplace_back(n);
        const double e0 = law.stored_energy(s0) / c.density;
        const auto rows = materials::drive(law, s0, c.density, e0, c.segments, c.settings);

        std::ostringstream out;
        out << "time,sxx,syy,szz,sxy,pressure,tau_bar";
        for (const auto g : granular) out << ',' << g;
        out << ",density,energy";
        std::vector<std::size_t> extra;
        for (std::size_t k = 0; k < names.size(); ++k)
          if (std::find(granular.begin(), granular.end(), names[k]) == granular.end()) {
            out << ',' << names[k];
            extra.push_back(k);
          }
        out << '\n' << std::setprecision(12);
        for (const auto& r : rows) {
          const Mat3 S = deviator(r.stress);
          out << r.time << ',' << r.stress(0, 0) << ',' << r.stress(1, 1) << ',' << r.stress(2, 2) << ','
              << r.stress(0, 1) << ',' << pressure(r.stress) << ',' << std::sqrt(0.5 * ddot(S, S));
          for (const auto g : granular) {
            const auto it = std::find(names.begin(), names.end(), std::string(g));
            out << ',';
            if (it == names.end()) out << "nan";
            else out << r.state[static_cast<std::size_t>(it - names.begin())];
          }
          out << ',' << r.density << ',' << r.energy;
          for (const auto k : extra) out << ',' << r.state[k];
          out << '\n';
        }
        io::write_atomically(csv_path, out.str());
        return static_cast<long>(rows.size());
      },
      c.material.law);
}

}  // namespace gransph::solver
