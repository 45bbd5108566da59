// gransph: the command-line program. Subcommands: run, check.
#include <CLI/CLI.hpp>
#include <omp.h>

#include <cstdio>
#include <iostream>

#include "gransph/core/error.hpp"
#include "gransph/io/case_file.hpp"
#include "gransph/particles/geometry.hpp"
#include "gransph/solver/run.hpp"

using namespace gransph;

namespace {

int check(const std::string& path, const std::vector<std::string>& sets) {
  const io::Case c = io::read_case(path, sets);
  long n = 0;
  for (const auto& b : c.bodies) {
    const auto pts = particles::fill(b.shape, b.dx, b.lattice);
    std::printf("body %-16s material %-12s dx %.3e m  %zu particles\n", b.name.c_str(), b.material.c_str(), b.dx,
                pts.size());
    n += static_cast<long>(pts.size());
  }
  std::printf("%s: valid (%zu materials, %zu bodies, %ld particles, end time %.4e s)\n", path.c_str(),
              c.materials.size(), c.bodies.size(), n, c.simulation.end_time);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"gransph: meshless (SPH) solver for ceramic powders under impact and explosive loading"};
  app.set_version_flag("--version", std::string("gransph ") + GRANSPH_VERSION);
  app.require_subcommand(1);

  std::string case_path, out_dir;
  std::vector<std::string> sets;
  int threads = 0;
  bool force = false, no_frames = false;

  auto* run = app.add_subcommand("run", "Run a case file to its end time");
  run->add_option("case", case_path, "Case file (TOML)")->required()->check(CLI::ExistingFile);
  run->add_option("--out", out_dir, "Output directory (default: output/<case name>)");
  run->add_option("--threads", threads, "OpenMP threads (default: all cores)")->check(CLI::PositiveNumber);
  run->add_option("--set", sets, "Override a case value: dotted.key=value (repeatable)");
  run->add_flag("--force", force, "Replace a previous run in the output directory");
  run->add_flag("--no-frames", no_frames, "Write no VTK frames (benchmarks)");

  auto* chk = app.add_subcommand("check", "Validate a case file without running it");
  chk->add_option("case", case_path, "Case file (TOML)")->required()->check(CLI::ExistingFile);
  chk->add_option("--set", sets, "Override a case value: dotted.key=value (repeatable)");

  CLI11_PARSE(app, argc, argv);
  try {
    if (chk->parsed()) return check(case_path, sets);
    const io::Case c = io::read_case(case_path, sets);
    solver::RunOptions o;
    o.out_dir = out_dir;
    o.threads = threads;
    o.force = force;
    o.write_frames = !no_frames;
    o.overrides = sets;
    const auto s = solver::run_case(c, o);
    std::printf("done: %ld particles, %ld steps to t = %.4e s in %.2f s wall (%.3e particle-steps/s, %d threads), "
                "%d frames\n",
                s.particles, s.steps, s.simulated_time, s.wall_time, s.particle_steps_per_second, s.threads,
                s.frames);
    return 0;
  } catch (const InputError& e) {
    std::fprintf(stderr, "gransph: input error: %s\n", e.what());
    return 2;
  } catch (const NumericalError& e) {
    std::fprintf(stderr, "gransph: run stopped: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gransph: error: %s\n", e.what());
    return 1;
  }
}
