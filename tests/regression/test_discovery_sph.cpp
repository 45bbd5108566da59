// The discrepancy workflow's SPH tier: the plate impact of
// cases/discovery/ss9402_experiment.toml as the model. The in-memory readings are the run's own
// probes, and one effect hidden in synthetic data is named, fitted and the gap closed.
#include <doctest/doctest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "gransph/discovery/workflow.hpp"
#include "gransph/io/case_file.hpp"
#include "gransph/solver/run.hpp"

using namespace gransph;
using namespace gransph::discovery;
namespace fs = std::filesystem;

namespace {
const std::string kExperiment = std::string(GRANSPH_SOURCE_DIR) + "/cases/discovery/ss9402_experiment.toml";
}  // namespace

TEST_CASE("face_table_matches_probes") {
  // solver::face_table (the SPH tier's model) and `gransph run`'s probe CSVs read the same faces
  // of the same run: every probe row (10 significant digits) equals the table's row at that step.
  const Experiment ex = read_experiment(kExperiment);
  auto o = ex.overrides;
  o.push_back("simulation.end_time=3e-7");
  const io::Case c = io::read_case(ex.case_path, o);
  const solver::Table t = solver::face_table(c);
  const fs::path dir = fs::temp_directory_path() / "gransph_face_table";
  solver::RunOptions ro;
  ro.out_dir = dir.string();
  ro.force = true;
  ro.write_frames = false;
  solver::run_case(c, ro);
  std::ifstream in(dir / "probes" / "rear_anvil.csv");
  std::string line;
  std::getline(in, line);
  REQUIRE(line == "time,normal_stress,shear_stress,normal_velocity,shear_velocity");
  const std::size_t q0 = t.column("rear_anvil.normal_stress");
  int rows = 0;
  double worst = 0;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::vector<double> v;
    for (std::string f; std::getline(ss, f, ',');) v.push_back(std::stod(f));
    REQUIRE(v.size() == 5);
    const auto it = std::min_element(t.rows.begin(), t.rows.end(), [&](const auto& a, const auto& b) {
      return std::abs(a[0] - v[0]) < std::abs(b[0] - v[0]);
    });
    REQUIRE(std::abs((*it)[0] - v[0]) <= 1e-9 * v[0] + 1e-20);
    for (std::size_t k = 0; k < 4; ++k) {  // stresses (Pa), then velocities (m/s)
      const double a = (*it)[q0 + k], b = v[k + 1], floor = k < 2 ? 1.0 : 1e-8;
      worst = std::max(worst, std::abs(a - b) / (std::abs(a) + floor));
    }
    ++rows;
  }
  MESSAGE(rows, " probe rows; largest relative difference ", worst);
  CHECK(rows >= 290);  // every 1 ns over 0.3 us
  CHECK(worst < 1e-9);
  fs::remove_all(dir);
}

TEST_CASE("discover_sph_hidden_effect") {
  // Rate dependence (T_R = 3e-10 s, not one of the score's probes 6.3e-11, 1e-9, 1.6e-8 s)
  // hidden in the plate impact's rear-anvil velocities (seed 11); the analysis starts with every
  // candidate off and never reads the truth. The recovery criteria: the right name alone, T_R
  // within max(3 sigma, 10%), chi2/dof within 1 +- 3 sqrt(2/nu), >= 80% of the excess misfit
  // removed. (tools/discovery_study sph runs every candidate over 3 seeds: cases/README.md.)
  // One thread: the 70-particle cell gains nothing from two, and a barrier every pass costs.
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const Problem p0 = load_problem(kExperiment);
  Values truth = off_values(candidate_pool(p0));
  truth["relaxation_time"] = 3e-10;
  const Problem p(p0.experiment(), synthesize(p0, truth, 11));
  const Report r = discover(p, {}, stderr);
  CAPTURE(r.outcome);
  MESSAGE(r.evaluations, " model evaluations in ", r.wall_time, " s");
  REQUIRE(r.added.size() == 1);
  CHECK(r.added[0] == "rate_dependence");
  CHECK(r.outcome == "consistent");
  const Recovery ok = recovery(r, truth);
  MESSAGE("T_R = ", r.final.values.back(), " +- ", r.final.sigma.back(), " s");
  CHECK(ok.parameters);
  CHECK(ok.chi2);
  CHECK(ok.excess);
  omp_set_num_threads(threads);
}
