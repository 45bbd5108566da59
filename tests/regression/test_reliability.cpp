// Reliability (cases/README.md "Reliability", "Checkpoint and restart"): a run stopped and restarted ends bit for bit
// where the uninterrupted run ends, whatever the thread counts; SIGTERM checkpoints and exits
// 143; a run that blows up stops naming step, time, particle, body and field and leaves its last
// good state; malformed inputs (tests/data/bad/manifest.tsv) fail with their message and write
// nothing.
#include <doctest/doctest.h>

#include "shell.hpp"

#include <omp.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>

#include "gransph/io/binary.hpp"
#include "gransph/io/case_file.hpp"
#include "gransph/solver/run.hpp"
#include "gransph/solver/simulation.hpp"

namespace fs = std::filesystem;
using namespace gransph;

using namespace gransph::testing;

TEST_CASE("restart_bit_identical") {
  // The SiC cylinder at 100 um to 3 us (granular law, copper, sector ghosts, contact, pressure
  // loads) and the SS-9402 plate to 0.2 us (impedance faces, probes): stopped at a step, then
  // restarted, at 1 and 2 threads either way round; every output file equals the uninterrupted
  // run's byte for byte (the checkpoint holds the full state, so equal checkpoints mean equal
  // states). The cylinder also stops 1, 60 and 300 steps after its first particle crossed a
  // sector face (found here by stepping a Simulation: the crossing is asserted): a restart that
  // wrapped the face particles again rotated their velocities (4.4 m/s off, a bug found and fixed).
  struct Job {
    std::string file;
    std::vector<std::string> sets;
    std::vector<long> stops;
    bool after_crossing;
  };
  const std::vector<Job> jobs = {
      {"cases/cylinder_collapse/sic.toml",
       {"spacing=100e-6", "simulation.end_time=3e-6", "outputs.vtk_interval=1e-6"},
       {437},
       true},
      {"cases/plate_impact/ss9402.toml", {"simulation.end_time=2e-7", "outputs.vtk_interval=5e-8"}, {1111}, false}};
  const fs::path root = fs::temp_directory_path() / "gransph_restart";
  fs::remove_all(root);
  for (const auto& j : jobs) {
    const io::Case c = io::read_case(src() + "/" + j.file, j.sets);
    solver::RunOptions o;
    o.overrides = j.sets;
    o.out_dir = (root / (c.name + "_whole")).string();
    omp_set_num_threads(2);  // the library runs on its caller's thread count
    const auto whole = solver::run_case(c, o);
    std::vector<std::pair<long, std::pair<int, int>>> stops;  // step, (threads before, after)
    for (const long stop : j.stops)
      for (const auto& ba : {std::pair{1, 2}, std::pair{2, 1}}) stops.push_back({stop, ba});
    if (j.after_crossing) {
      solver::Simulation sim(c);
      while (sim.face_crossings() == 0 && sim.steps() < whole.steps) sim.step();
      REQUIRE(sim.face_crossings() > 0);  // a particle crossed a sector face
      const long first = sim.steps();
      MESSAGE(c.name, ": first sector-face crossing in step ", first);
      for (const long later : {1L, 60L, 300L}) stops.push_back({first + later, {1, 2}});
    }
    for (const auto& [stop, threads] : stops) {
      const auto [before, after] = threads;
      REQUIRE(whole.steps > stop);
      CAPTURE(j.file);
      CAPTURE(stop);
      CAPTURE(before);
      solver::RunOptions s = o;
      s.out_dir = (root / (c.name + "_stopped_" + std::to_string(stop) + "_" + std::to_string(before))).string();
      s.stop_at_step = stop;
      omp_set_num_threads(before);
      CHECK_THROWS_AS(solver::run_case(c, s), solver::Interrupted);
      CHECK(!fs::exists(fs::path(s.out_dir) / "summary.json"));
      solver::RunOptions r;
      omp_set_num_threads(after);
      const auto rest = solver::restart_run(s.out_dir, r);
      CHECK(rest.steps == whole.steps);
      const int files = compare_runs(o.out_dir, s.out_dir);
      MESSAGE(c.name, ": stopped at step ", stop, " of ", whole.steps, " on ", before, " thread(s), restarted on ",
              after, ": ", files, " files byte-identical");
      CHECK(files >= 5);
      // A finished run is not restarted.
      CHECK_THROWS_AS(solver::restart_run(s.out_dir, r), InputError);
    }
  }
  omp_set_num_threads(omp_get_num_procs());
  fs::remove_all(root);
}

TEST_CASE("restart_sigterm") {
  // The CLI under SIGTERM: the loop finishes its step, writes the checkpoint and exits 143
  // (128 + 15); `gransph run --restart` finishes the run; it equals the uninterrupted run. A
  // corrupted checkpoint is refused by its hash, never read.
  const fs::path root = fs::temp_directory_path() / "gransph_sigterm";
  fs::remove_all(root);
  fs::create_directories(root);
  const std::string run = bin() + " run " + src() + "/cases/cylinder_collapse/sic.toml --set spacing=100e-6" +
                          " --set simulation.end_time=4e-6 --threads 2 --out ";
  REQUIRE(sh(run + (root / "whole").string()).code == 0);
  const fs::path cut = root / "cut";
  const pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", ("exec " + run + cut.string() + " >/dev/null 2>&1").c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  // Signal once the stepping loop runs (histories.csv has rows beyond the first).
  const auto t0 = std::chrono::steady_clock::now();
  auto rows = [&] {
    std::ifstream f(cut / "histories.csv");
    long n = 0;
    for (std::string l; std::getline(f, l);) ++n;
    return n;
  };
  while (rows() < 4 && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60))
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  REQUIRE(WIFEXITED(status));
  const int code = WEXITSTATUS(status);
  MESSAGE("exit code after SIGTERM ", code, " with ", rows(), " history rows written");
  CHECK(code == 143);
  CHECK(fs::exists(cut / "checkpoint.bin"));
  CHECK(!fs::exists(cut / "checkpoint.bin.tmp"));
  CHECK(!fs::exists(cut / "summary.json"));
  // A copy with one byte flipped is refused, naming the hash.
  const fs::path bad = root / "bad";
  fs::create_directories(bad);
  std::string bytes = slurp(cut / "checkpoint.bin");
  bytes[bytes.size() / 2] ^= 0x5a;
  { std::ofstream(bad / "checkpoint.bin", std::ios::binary) << bytes; }
  const auto refused = sh(bin() + " run --restart " + bad.string());
  CHECK(refused.code == 2);
  CHECK(refused.out.find("hash does not match") != std::string::npos);
  const auto again = sh(bin() + " run --restart " + cut.string() + " --threads 1");
  CAPTURE(again.out);
  REQUIRE(again.code == 0);
  CHECK(compare_runs(root / "whole", cut) >= 5);
  fs::remove_all(root);
}

TEST_CASE("guard_non_finite") {
  // tests/data/unstable_ring.toml takes a fixed step of 1.35 h/c_l (unstable): the velocities
  // blow up at step 98. The run stops (exit 3) naming step, time, particle, body and field;
  // failure.txt says the same; the last good state (step 50, the last of the 50-step
  // snapshots: kSnapshotEvery in src/solver/run.cpp) is the checkpoint and the series' last
  // frame (t = 50 x 3.5e-8 s); there is no summary.json.
  const fs::path out = fs::temp_directory_path() / "gransph_guard";
  fs::remove_all(out);
  // The plausibility guards off: they stop this run at step 10 (test_guards.cpp).
  const auto r = sh(bin() + " run " + src() + "/tests/data/unstable_ring.toml --threads 2 --out " + out.string() +
                    " --set guards.energy_balance=0 --set guards.speed_factor=0 --set guards.negative_energy=0");
  CAPTURE(r.out);
  CHECK(r.code == 3);
  for (const char* part :
       {"step 98,", "t = 3.43e-06 s", "particle 18 of body 'ring'", "non-finite velocity", "last good state (step 50"})
    CHECK(r.out.find(part) != std::string::npos);
  CHECK(fs::exists(out / "failure.txt"));
  CHECK(slurp(out / "failure.txt").find("particle 18 of body 'ring'") != std::string::npos);
  CHECK(!fs::exists(out / "summary.json"));
  CHECK(fs::exists(out / "frames" / "frame_000001.vtp"));
  CHECK(slurp(out / "unstable_ring.pvd").find("timestep=\"1.75") != std::string::npos);
  fs::remove_all(out);
}

TEST_CASE("guard_law_failure") {
  // The plate impact (4 um cell) with mu(0) = 0.3 < mu_cv and no friction evolution: beta < 0 for
  // ever (eq. 14), the powder contracts under shear towards full density, and at eta = 0.99998 the
  // Anand-Gu return has no admissible state (step 4681). The law reports the failure in its
  // Status inside the OpenMP loop of the material update (two threads here): the run must stop
  // like any other failure (exit 3, the particle, its body and the step named, failure.txt, the
  // last good state kept, no summary.json).
  const fs::path out = fs::temp_directory_path() / "gransph_law_failure";
  fs::remove_all(out);
  std::string sets;
  for (const char* s : {"bodies.rear_anvil.dx=4e-6", "bodies.powder.dx=4e-6", "bodies.front_anvil.dx=4e-6",
                        "materials.al2o3.mu0=0.3", "materials.al2o3.h_mu=0"})
    sets += std::string(" --set ") + s;
  const auto r = sh(bin() + " run " + src() + "/cases/plate_impact/ss9402.toml" + sets +
                    " --threads 2 --no-frames --out " + out.string());
  CAPTURE(r.out);
  CHECK(r.code == 3);
  for (const char* part : {"step 4681,", "particle 58 of body 'powder'", "the material update failed",
                           "no admissible active set", "last good state (step 4650"})
    CHECK(r.out.find(part) != std::string::npos);
  CHECK(fs::exists(out / "failure.txt"));
  CHECK(slurp(out / "failure.txt").find("the material update failed") != std::string::npos);
  CHECK(!fs::exists(out / "summary.json"));
  fs::remove_all(out);
}

TEST_CASE("run_dir_lock") {
  // One run owns its output directory: while a run writes it, a second run, a --force and a
  // --restart on it are refused naming the pid (two runs 50 ms apart each ended rc 0 with the
  // other's files mixed in); once it has stopped, --force replaces it.
  const fs::path out = fs::temp_directory_path() / "gransph_lock";
  fs::remove_all(out);
  const std::string run =
      bin() + " run " + src() + "/cases/verification/taylor_bar.toml --threads 1 --out " + out.string();
  const pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", ("exec " + run + " >/dev/null 2>&1").c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  for (int k = 0; k < 300 && !fs::exists(out / "histories.csv"); ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  REQUIRE(fs::exists(out / "histories.csv"));
  const std::string holder = "is in use by pid " + std::to_string(pid);
  for (const std::string& cmd : {run + " --force", run, bin() + " run --restart " + out.string()}) {
    const auto r = sh(cmd);
    CAPTURE(cmd);
    CAPTURE(r.out);
    CHECK(r.code == 2);
    CHECK(r.out.find(holder) != std::string::npos);
  }
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  CHECK(WEXITSTATUS(status) == 143);
  const auto again = sh(run + " --force --no-frames --set simulation.end_time=1e-8");
  CAPTURE(again.out);
  CHECK(again.code == 0);
  fs::remove_all(out);
}

TEST_CASE("interval_below_step") {
  // Output intervals far below the step (1e-30 s: `next += interval` no longer moved the
  // schedule, and the run hung at 100% CPU deaf to SIGTERM): each schedule serves every step, the
  // run finishes, and `check` and `run` warn naming the key. The plate's elastic-limit layer to
  // 1e-7 s; a timeout of 120 s stands for the hang.
  const fs::path out = fs::temp_directory_path() / "gransph_tiny_interval";
  fs::remove_all(out);
  std::string sets;
  for (const char* s : {"outputs.history_interval=1e-30", "outputs.vtk_interval=1e-30",
                        "outputs.checkpoint_interval=1e-30", "impedance_faces.rear_anvil.probe_interval=1e-30"})
    sets += std::string(" --set ") + s;
  const std::string file = src() + "/cases/plate_impact/elastic_limit.toml";
  const auto chk = sh(bin() + " check " + file + sets);
  CAPTURE(chk.out);
  CHECK(chk.code == 0);
  for (const char* key : {"'outputs.history_interval'", "'outputs.vtk_interval'", "'outputs.checkpoint_interval'",
                          "'impedance_faces.rear_anvil.probe_interval'"})
    CHECK(chk.out.find(key) != std::string::npos);
  const auto r = sh("timeout 120 " + bin() + " run " + file + sets + " --threads 1 --out " + out.string());
  CAPTURE(r.out);
  REQUIRE(r.code == 0);
  CHECK(r.out.find("below the step") != std::string::npos);
  // A row every step: the header, step 0 and one per step.
  auto lines = [](const fs::path& f) {
    std::ifstream in(f);
    long n = 0;
    for (std::string l; std::getline(in, l);) ++n;
    return n;
  };
  const std::string summary = slurp(out / "summary.json");
  const auto at = summary.find("\"steps\":");
  REQUIRE(at != std::string::npos);
  const long steps = std::stol(summary.substr(at + 8));
  CHECK(lines(out / "histories.csv") == steps + 2);
  CHECK(lines(out / "probes" / "rear_anvil.csv") == steps + 2);
  fs::remove_all(out);
}

TEST_CASE("bad_inputs") {
  // Every row of tests/data/bad/manifest.tsv: the command exits with its code, its error holds
  // the row's text (file:line and key, or file:line and column), and the output path it was
  // given does not exist afterwards.
  const fs::path dir = fs::path(src()) / "tests" / "data" / "bad";
  std::ifstream f(dir / "manifest.tsv");
  REQUIRE(f);
  int rows = 0;
  std::set<std::string> inputs;
  for (std::string line; std::getline(f, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> col;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, '\t');) col.push_back(c);
    REQUIRE(col.size() == 4);
    const std::string &cmd = col[0], &input = col[1], &message = col[3];
    const int code = std::stoi(col[2]);
    const fs::path out = fs::temp_directory_path() / ("gransph_bad_" + std::to_string(rows));
    fs::remove_all(out);
    std::string args;
    fs::path written = out;
    if (cmd == "run")
      args = "run " + input + " --out " + out.string();
    else if (cmd == "discover")
      args = "discover --experiment " + input + " --out " + out.string();
    else if (cmd == "point")
      args = "point " + input + " --out " + out.string() + ".csv", written = out.string() + ".csv";
    else if (cmd == "cli")
      args = input;  // a command line as it stands
    else if (cmd == "out")
      args = "run " + src() + "/cases/verification/rings.toml --out " + input, written = dir / input;
    else
      FAIL("unknown command in manifest: ", cmd);
    const auto r = sh("cd " + dir.string() + " && " + bin() + " " + args);
    CAPTURE(line);
    CAPTURE(r.out);
    CHECK(r.code == code);
    CHECK(r.out.find(message) != std::string::npos);
    CHECK(!fs::exists(written));
    inputs.insert(input);
    ++rows;
  }
  MESSAGE(rows, " malformed inputs checked");
  CHECK(rows >= 30);
  CHECK(inputs.size() == static_cast<std::size_t>(rows));  // each input once
}
