// Output that cannot be written (README "Exit codes"): a device that fills in the middle of a
// frame, a history row, a probe row, the .pvd or a checkpoint stops the run with exit 5 and a
// message naming the file, keeps only complete files (no .tmp, histories ending on a whole row,
// every frame the .pvd lists present) and a checkpoint; a restart once space is back ends bit
// for bit where the uninterrupted run ends. A restart refuses a run directory whose appended
// files, frames or folders no longer match its checkpoint. The full device is tests/faults/
// full_disk.cpp, preloaded into the binary (LD_PRELOAD).
#include <doctest/doctest.h>

#include "shell.hpp"

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace gransph::testing;

namespace {

const std::string kPlate = " run " + src() +
                           "/cases/plate_impact/ss9402.toml --threads 1"
                           " --set simulation.end_time=2e-7 --set outputs.vtk_interval=5e-8"
                           " --set outputs.checkpoint_interval=6e-8";

/// The files a .pvd lists, relative to its directory.
std::vector<std::string> pvd_frames(const fs::path& pvd) {
  const std::string t = slurp(pvd);
  std::vector<std::string> out;
  const std::regex re("file=\"([^\"]+)\"");
  for (auto it = std::sregex_iterator(t.begin(), t.end(), re); it != std::sregex_iterator(); ++it)
    out.push_back((*it)[1]);
  return out;
}

/// What a stopped run must have kept: no temporary, no summary, a checkpoint, the histories
/// ending on a complete row of 13 fields, every listed frame.
void check_kept(const fs::path& dir) {
  for (const auto& e : fs::recursive_directory_iterator(dir)) CHECK(e.path().extension() != ".tmp");
  CHECK(!fs::exists(dir / "summary.json"));
  CHECK(fs::exists(dir / "checkpoint.bin"));
  const std::string h = slurp(dir / "histories.csv");
  REQUIRE(!h.empty());
  CHECK(h.back() == '\n');
  std::ifstream in(dir / "histories.csv");
  for (std::string row; std::getline(in, row);) {
    CAPTURE(row);
    CHECK(std::count(row.begin(), row.end(), ',') == 12);
  }
  for (const auto& f : pvd_frames(dir / "ss9402.pvd")) CHECK(fs::exists(dir / f));
}

}  // namespace

TEST_CASE("output_faults") {
  const fs::path root = fs::temp_directory_path() / "gransph_output_faults";
  fs::remove_all(root);
  fs::create_directories(root);
  const fs::path whole = root / "whole";
  REQUIRE(sh(bin() + kPlate + " --out " + whole.string()).code == 0);
  // Where the device fills: the file (a part of its path) and the bytes it takes before.
  struct Fault {
    std::string match;
    long bytes;
  };
  const std::vector<Fault> faults = {{"frame_000002", 5000},
                                     {"histories.csv", 3000},
                                     {"rear_anvil.csv", 6000},
                                     {"ss9402.pvd", 700},
                                     {"checkpoint.bin", 100000}};
  int n = 0;
  for (const auto& f : faults) {
    CAPTURE(f.match);
    const fs::path dir = root / ("fault_" + std::to_string(n++));
    const auto r = sh("GRANSPH_FULL_DISK_MATCH=" + f.match + " GRANSPH_FULL_DISK_BYTES=" + std::to_string(f.bytes) +
                      " LD_PRELOAD=" + GRANSPH_FULL_DISK + " " + bin() + kPlate + " --out " + dir.string());
    CAPTURE(r.out);
    CHECK(r.code == 5);
    CHECK(r.out.find("output error: no space left on device while writing " + dir.string()) != std::string::npos);
    CHECK(r.out.find(f.match) != std::string::npos);
    check_kept(dir);
    // Space is back: the restart ends where the uninterrupted run ends, byte for byte.
    const auto back = sh(bin() + " run --threads 1 --restart " + dir.string());
    CAPTURE(back.out);
    REQUIRE(back.code == 0);
    const int files = compare_runs(whole, dir);
    MESSAGE("device full at ", f.match, " after ", f.bytes, " bytes: exit 5, restarted: ", files,
            " files byte-identical");
    CHECK(files >= 8);
  }
  fs::remove_all(root);
}

TEST_CASE("restart_checks_outputs") {
  // A run stopped at step 600 (checkpoint, 4 frames, histories, 2 probes); each copy of it is
  // damaged one way and its restart refused (exit 2) naming what is wrong; the undamaged copy
  // restarts.
  const fs::path root = fs::temp_directory_path() / "gransph_restart_checks";
  fs::remove_all(root);
  fs::create_directories(root);
  const fs::path stopped = root / "stopped";
  REQUIRE(sh(bin() + kPlate + " --stop-at-step 600 --out " + stopped.string()).code == 4);
  struct Damage {
    std::string name, message;
    void (*apply)(const fs::path&);
  };
  const std::vector<Damage> damages = {
      {"histories cut short", "histories.csv holds",
       [](const fs::path& d) { fs::resize_file(d / "histories.csv", fs::file_size(d / "histories.csv") / 2); }},
      {"histories row edited", "does not end a row",
       [](const fs::path& d) {
         // The checkpoint's length holds, the row there no longer ends: the file was rewritten.
         std::string t = slurp(d / "histories.csv");
         t.erase(t.find('\n'), 1);
         t += "0\n";
         std::ofstream(d / "histories.csv", std::ios::binary | std::ios::trunc) << t;
       }},
      {"a frame deleted", "frame_000001.vtp, listed at",
       [](const fs::path& d) { fs::remove(d / "frames" / "frame_000001.vtp"); }},
      {"frames folder deleted", "frames is missing", [](const fs::path& d) { fs::remove_all(d / "frames"); }},
      {"probes folder deleted", "rear_anvil.csv is missing", [](const fs::path& d) { fs::remove_all(d / "probes"); }},
  };
  int n = 0;
  for (const auto& dmg : damages) {
    CAPTURE(dmg.name);
    const fs::path dir = root / ("damaged_" + std::to_string(n++));
    fs::copy(stopped, dir, fs::copy_options::recursive);
    dmg.apply(dir);
    const auto r = sh(bin() + " run --threads 1 --restart " + dir.string());
    CAPTURE(r.out);
    CHECK(r.code == 2);
    CHECK(r.out.find(dmg.message) != std::string::npos);
    CHECK(r.out.find("the run cannot be continued") != std::string::npos);
    CHECK(!fs::exists(dir / "summary.json"));
  }
  const auto ok = sh(bin() + " run --threads 1 --restart " + stopped.string());
  CAPTURE(ok.out);
  CHECK(ok.code == 0);
  fs::remove_all(root);
}

TEST_CASE("restart_checks_inputs") {
  // The SS-9402 case and its two material files copied to a scratch tree and run by a relative
  // path, stopped at step 300: the restart from another working directory finds them (it said
  // "case file ... no longer exists"); after either material file is edited the restart is
  // refused naming it (a review found a run that went on with an edited material file: 1,288 steps where the case takes 1,218).
  const fs::path root = fs::temp_directory_path() / "gransph_restart_inputs";
  fs::remove_all(root);
  const fs::path plate = root / "cases" / "plate_impact", mats = root / "cases" / "materials";
  fs::create_directories(plate);
  fs::create_directories(mats);
  fs::copy_file(src() + "/cases/plate_impact/ss9402.toml", plate / "ss9402.toml");
  fs::copy_file(src() + "/cases/plate_impact/hampden_steel.toml", plate / "hampden_steel.toml");
  fs::copy_file(src() + "/cases/materials/al2o3_text_mu_cv.toml", mats / "al2o3_text_mu_cv.toml");
  const fs::path stopped = root / "stopped";
  const auto r =
      sh("cd " + plate.string() + " && " + bin() +
         " run ss9402.toml --threads 1 --set simulation.end_time=1e-7 --stop-at-step 300 --out ../../stopped");
  CAPTURE(r.out);
  REQUIRE(r.code == 4);
  const auto copy = [&](const std::string& name) {
    fs::copy(stopped, root / name, fs::copy_options::recursive);
    return root / name;
  };
  const fs::path same = copy("same"), al2o3 = copy("al2o3_edited"), steel = copy("steel_edited");
  const auto ok = sh("cd / && " + bin() + " run --threads 1 --restart " + same.string());
  CAPTURE(ok.out);
  CHECK(ok.code == 0);
  for (const auto& [dir, file] :
       {std::pair{al2o3, mats / "al2o3_text_mu_cv.toml"}, std::pair{steel, plate / "hampden_steel.toml"}}) {
    CAPTURE(file);
    const std::string was = slurp(file);
    std::ofstream(file, std::ios::app) << "# edited\n";
    const auto e = sh("cd / && " + bin() + " run --threads 1 --restart " + dir.string());
    CAPTURE(e.out);
    CHECK(e.code == 2);
    CHECK(e.out.find("material file " + fs::weakly_canonical(file).string() + " changed since the checkpoint") !=
          std::string::npos);
    std::ofstream(file, std::ios::binary | std::ios::trunc) << was;  // one edit at a time
  }
  fs::remove_all(root);
}
