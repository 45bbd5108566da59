// The plausibility guards (case [guards], README "Exit codes"): runs that go wrong while staying
// finite stop with exit 3 like a non-finite value does, naming the step, the particle or the
// energies, the key and its threshold, with the last good state as the checkpoint and no
// summary.json. Before them, each of these runs ended rc 0 (an 8 km/s copper impact without
// viscosity: specific internal energies of -0.17 c^2, |v| of 1.8 (c + v0)).
#include <doctest/doctest.h>

#include "shell.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace gransph::testing;

TEST_CASE("guard_plausibility") {
  const std::string impact = " run " + src() +
                             "/cases/verification/copper_impact.toml --threads 2 --no-frames"
                             " --set bodies.flyer.velocity=[8000.0,0.0] --set sph.viscosity.alpha=0"
                             " --set sph.viscosity.beta=0";
  struct Job {
    std::string what, args;
    std::vector<std::string> parts;
  };
  const std::vector<Job> jobs = {
      // A fixed step 1.35 h / c_l: the energy grows from nothing (NaN at step 98 without the guard;
      // at a stable 2.5e-8 s the balance holds to 0.17%).
      {"unstable step",
       " run " + src() + "/tests/data/unstable_ring.toml --threads 1",
       {"step 10,", "energy balance is off by", "key 'guards.energy_balance' = 0.1", "last good state (step 0"}},
      // The inviscid 8 km/s impact: the first particle to go below -1e-3 c_ref^2.
      {"negative energy",
       impact,
       {"step 56,", "particle 48 of body 'flyer'", "key 'guards.negative_energy' = 0.001", "c_ref = 4774.5"}},
      // The same run with the energy guard off and a speed bound of 1.5 (c_ref + v_ref).
      {"speed",
       impact + " --set guards.negative_energy=0 --set guards.speed_factor=1.5",
       {"faster than key 'guards.speed_factor' = 1.5", "the largest initial speed 8000 m/s"}},
  };
  int n = 0;
  for (const auto& j : jobs) {
    CAPTURE(j.what);
    const fs::path out = fs::temp_directory_path() / ("gransph_guard_" + std::to_string(n++));
    fs::remove_all(out);
    const auto r = sh(bin() + j.args + " --out " + out.string());
    CAPTURE(r.out);
    CHECK(r.code == 3);
    for (const auto& part : j.parts) CHECK(r.out.find(part) != std::string::npos);
    CHECK(fs::exists(out / "checkpoint.bin"));
    CHECK(fs::exists(out / "failure.txt"));
    CHECK(!fs::exists(out / "summary.json"));
    fs::remove_all(out);
  }
  // A bound below 1 is refused (an input error naming the key).
  const auto bad =
      sh(bin() + " check " + src() + "/cases/verification/copper_impact.toml --set guards.speed_factor=0.5");
  CAPTURE(bad.out);
  CHECK(bad.code == 2);
  CHECK(bad.out.find("key 'guards.speed_factor': must be >= 1") != std::string::npos);
}
