#include "gransph/core/error.hpp"
#include "gransph/solver/run.hpp"
#include "gransph/solver/simulation.hpp"

namespace gransph::solver {

Table face_table(const io::Case& c) {
  if (c.impedance_faces.empty()) throw InputError(c.path + ": the case has no [[impedance_faces]] to read");
  Simulation sim(c);
  Table t;
  t.columns.emplace_back("time");
  for (const auto& f : c.impedance_faces)
    for (const char* q : {"normal_stress", "shear_stress", "normal_velocity", "shear_velocity"})
      t.columns.push_back(f.name + "." + q);
  auto record = [&] {
    std::vector<double> row{sim.time()};
    for (std::size_t k = 0; k < c.impedance_faces.size(); ++k) {
      const auto r = sim.face_reading(k);
      row.insert(row.end(), {r.normal_stress, r.shear_stress, r.normal_velocity, r.shear_velocity});
    }
    t.rows.push_back(std::move(row));
  };
  record();
  while (!sim.finished()) {
    sim.step();
    record();
  }
  return t;
}

}  // namespace gransph::solver
