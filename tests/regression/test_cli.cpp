// The command-line program end to end: a short run writes a complete output directory, a second
// run into it is refused without --force, a bad case file fails with file:line and key, and so
// do bad overrides.
#include <doctest/doctest.h>

#include "shell.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

using namespace gransph::testing;

TEST_CASE("cli_run") {
  const fs::path out = fs::temp_directory_path() / "gransph_cli_run";
  fs::remove_all(out);
  const std::string run = bin() + " run " + src() + "/cases/verification/rings.toml --set simulation.end_time=2e-7" +
                          " --set outputs.vtk_interval=1e-7 --threads 2 --out " + out.string();
  auto r = sh(run);
  CAPTURE(r.out);
  REQUIRE(r.code == 0);
  CHECK(fs::exists(out / "rings.pvd"));
  CHECK(fs::exists(out / "summary.json"));
  CHECK(fs::exists(out / "frames" / "frame_000000.vtp"));
  CHECK(fs::exists(out / "frames" / "frame_000002.vtp"));
  for (const auto& e : fs::recursive_directory_iterator(out)) CHECK(e.path().extension() != ".tmp");
  std::ifstream pvd(out / "rings.pvd");
  std::stringstream ps;
  ps << pvd.rdbuf();
  CHECK(ps.str().find("frames/frame_000002.vtp") != std::string::npos);
  std::ifstream hist(out / "histories.csv");
  std::string header;
  std::getline(hist, header);
  CHECK(header ==
        "time,step,dt,kinetic,strain,internal,total,boundary_work,momentum_x,momentum_y,contact_work,"
        "angular_momentum,closest_contact");
  std::ifstream js(out / "summary.json");
  std::stringstream ss;
  ss << js.rdbuf();
  CHECK(ss.str().find("\"particles\": 17592") != std::string::npos);
  CHECK(ss.str().find("\"steps\": 20") != std::string::npos);
  CHECK(ss.str().find("\"threads\": 2") != std::string::npos);

  // A previous run is not overwritten without --force.
  r = sh(run);
  CHECK(r.code == 2);
  CHECK(r.out.find("holds a previous run") != std::string::npos);
  CHECK(sh(run + " --force").code == 0);

  // check: valid and invalid files.
  r = sh(bin() + " check " + src() + "/cases/verification/elastic_wave.toml");
  CHECK(r.code == 0);
  CHECK(r.out.find("valid") != std::string::npos);
  r = sh(bin() + " check " + src() + "/cases/verification/elastic_wave.toml --set sph.kernel=gauss");
  CHECK(r.code == 2);
  CHECK(r.out.find("--set sph.kernel:1: key 'sph.kernel': unknown value \"gauss\"") != std::string::npos);
  r = sh(bin() + " --version");
  CHECK(r.code == 0);
  CHECK(r.out.find("gransph ") == 0);

  // The commands that write one file or a report make its directory, as run does.
  const fs::path fresh = out / "new" / "deeper";
  r = sh(bin() + " profile " + out.string() + " --out " + (fresh / "p.csv").string());
  CAPTURE(r.out);
  CHECK(r.code == 0);
  CHECK(fs::exists(fresh / "p.csv"));
  CHECK(r.out.find("rows of pressure") != std::string::npos);  // the rings have no eta: pressure
  r = sh(bin() + " point " + src() + "/cases/point/al2o3_compaction.toml --out " +
         (fresh / "point" / "x.csv").string());
  CHECK(r.code == 0);
  CHECK(fs::exists(fresh / "point" / "x.csv"));
}

TEST_CASE("cli_bad_overrides") {
  // Overrides the bad-input manifest cannot express (it runs files): each exits 2 naming the
  // override, where the old binary crashed, wrapped, ran or silently dropped part of the value.
  const std::string rings = bin() + " check " + src() + "/cases/verification/rings.toml";
  const std::string point = bin() + " point " + src() + "/cases/point/copper_uniaxial_strain.toml";
  const std::string csv = (fs::temp_directory_path() / "gransph_cli_bad_overrides.csv").string();
  fs::remove(csv);
  std::string deep;  // inline tables 5,000 deep: a stack overflow (rc 139)
  for (int k = 0; k < 5000; ++k) deep += "{a = ";
  deep += "1" + std::string(5000, '}');
  struct Bad {
    std::string cmd, message;
  };
  const std::vector<Bad> bad = {
      {rings + " --set 'sph.x=" + deep + "'", "--set sph.x:1: arrays and inline tables nest deeper than 64 levels"},
      {rings + " --set bodies.99999999999999999999999.dx=1",
       "--set bodies.99999999999999999999999.dx=1: no element '99999999999999999999999' in 'bodies'"},
      {rings + " --set \"$(printf 'simulation.end_time=1e-6\\n[evil]')\"",
       "--set simulation.end_time: the value holds a control character (code 10, a newline?)"},
      {rings + " --set sph.artificial_stress.exponent=4294967300",
       "--set sph.artificial_stress.exponent:1: key 'sph.artificial_stress.exponent': must be in 1..12, got "
       "4294967300"},
      {point + " --out " + csv + " --set point.dt=1e-300",
       "key 'segments[0].duration': 1e-06 s in steps of point.dt = 1e-300 s needs 1e+294 steps"},
  };
  for (const auto& b : bad) {
    const auto r = sh(b.cmd);
    CAPTURE(b.message);
    CAPTURE(r.out);
    CHECK(r.code == 2);
    CHECK(r.out.find(b.message) != std::string::npos);
    CHECK(!fs::exists(csv));
  }
  // A nested key changes that key alone: the old binary replaced the file's whole [eos] table.
  const auto r = sh(point + " --out " + csv + " --set material.eos.sound_speed=3900");
  CAPTURE(r.out);
  CHECK(r.code == 0);
  CHECK(fs::exists(csv));
  fs::remove(csv);
}

TEST_CASE("cli_init") {
  // Each case template is its shipped case with the material files inline: run side by side, the
  // two give the same histories and probes, byte for byte (the inlined values are exact).
  const fs::path dir = fs::temp_directory_path() / "gransph_cli_init";
  fs::remove_all(dir);
  fs::create_directories(dir);
  auto r = sh(bin() + " init");
  CHECK(r.code == 0);
  for (const char* k : {"anand_gu", "copper", "johnson_cook", "von_mises", "elastic", "plate", "cylinder", "point"})
    CHECK(r.out.find(std::string("\n  ") + k + " ") != std::string::npos);

  struct Pair {
    std::string kind, shipped, settings;
    std::vector<std::string> compared;
  };
  const std::vector<Pair> runs{
      {"plate",
       "cases/plate_impact/ss9402.toml",
       " --set simulation.end_time=3e-8",
       {"histories.csv", "probes/rear_anvil.csv", "probes/front_anvil.csv"}},
      {"cylinder",
       "cases/cylinder_collapse/sic.toml",
       " --set spacing=200e-6 --set simulation.end_time=3e-7",
       {"histories.csv"}},
  };
  for (const auto& p : runs) {
    CAPTURE(p.kind);
    const std::string file = (dir / (p.kind + ".toml")).string();
    r = sh(bin() + " init " + p.kind + " --out " + file);
    REQUIRE(r.code == 0);
    CHECK(slurp(file).find("\nfile =") == std::string::npos);  // no material file left to find
    REQUIRE(
        sh(bin() + " run " + file + p.settings + " --no-frames --threads 1 --out " + (dir / "t").string() + " --force")
            .code == 0);
    REQUIRE(sh(bin() + " run " + src() + "/" + p.shipped + p.settings + " --no-frames --threads 1 --out " +
               (dir / "s").string() + " --force")
                .code == 0);
    for (const auto& f : p.compared) {
      CAPTURE(f);
      CHECK(slurp(dir / "t" / f) == slurp(dir / "s" / f));
    }
  }
  REQUIRE(sh(bin() + " init point --out " + (dir / "point.toml").string()).code == 0);
  REQUIRE(sh(bin() + " point " + (dir / "point.toml").string() + " --out " + (dir / "t.csv").string()).code == 0);
  REQUIRE(sh(bin() + " point " + src() + "/cases/point/al2o3_compaction.toml --out " + (dir / "s.csv").string()).code ==
          0);
  CHECK(slurp(dir / "t.csv") == slurp(dir / "s.csv"));

  // An existing file is kept without --force; an unknown template names the nearest.
  r = sh(bin() + " init plate --out " + (dir / "plate.toml").string());
  CHECK(r.code == 2);
  CHECK(r.out.find("exists (--force replaces it)") != std::string::npos);
  r = sh(bin() + " init cylindre");
  CHECK(r.code == 2);
  CHECK(r.out.find("did you mean 'cylinder'") != std::string::npos);
}
