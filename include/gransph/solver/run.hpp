#pragma once
// Running a case to its end time with its outputs: VTK frames and the .pvd series, histories.csv,
// a progress line, and summary.json. summary.json is written last: a directory without it holds
// an unfinished run (every frame and history row in it is complete nonetheless).
#include <string>
#include <vector>

#include "gransph/io/case_file.hpp"

namespace gransph::solver {

struct RunOptions {
  std::string out_dir;                 ///< default: output/<case name>
  int threads = 0;                     ///< 0: OpenMP's default
  bool force = false;                  ///< replace a previous run in out_dir
  bool write_frames = true;            ///< false: no VTK output (benchmarks)
  std::vector<std::string> overrides;  ///< recorded in the summary
};

struct RunSummary {
  long steps = 0;
  long particles = 0;
  long rebuilds = 0;
  double simulated_time = 0.0;
  double wall_time = 0.0;       ///< whole run, s (set-up, steps, outputs)
  double step_wall_time = 0.0;  ///< the stepping loop, s (steps and the outputs inside it)
  double particle_steps_per_second = 0.0;  ///< particles * steps / step_wall_time
  int threads = 1;
  int frames = 0;
};

/// Prepare the output directory (refusing a previous run unless force), run, write outputs.
RunSummary run_case(const io::Case& c, const RunOptions& o);

}  // namespace gransph::solver
