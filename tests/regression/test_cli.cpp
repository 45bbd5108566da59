// The command-line program end to end: a short run writes a complete output directory, a second
// run into it is refused without --force, a bad case file fails with file:line and key.
#include <doctest/doctest.h>

#include "shell.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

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
  CHECK(header == "time,step,dt,kinetic,strain,internal,total,boundary_work,momentum_x,momentum_y,contact_work,"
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
  CHECK(r.out.find("gransph ") == 0);
}
