#pragma once
// Running a case to its end time with its outputs: VTK frames and the .pvd series, histories.csv,
// a progress line, and summary.json. summary.json is written last: a directory without it holds
// an unfinished run (every frame and history row in it is complete nonetheless).
#include <stdexcept>
#include <string>
#include <vector>

#include "gransph/io/case_file.hpp"
#include "gransph/solver/table.hpp"

namespace gransph::solver {

struct RunOptions {
  std::string out_dir;                 ///< default: output/<case name>
  bool force = false;                  ///< replace a previous run in out_dir
  bool write_frames = true;            ///< false: no VTK output (benchmarks)
  std::vector<std::string> overrides;  ///< recorded in the summary and the checkpoint
  /// Stop after this step as SIGINT/SIGTERM would (checkpoint written, Interrupted thrown);
  /// -1: never. For tests of the restart.
  long stop_at_step = -1;
  bool restart = false;  ///< set by restart_run
  /// Choose the thread count, from 1 to OpenMP's maximum, by timing the steps (ThreadGovernor,
  /// core/thread_governor.hpp); the command line sets it when the user gave no count.
  bool adaptive_threads = false;
};

/// A run stopped by SIGINT/SIGTERM (or stop_at_step) after writing its checkpoint.
struct Interrupted : std::runtime_error {
  Interrupted(int sig, const std::string& what) : std::runtime_error(what), signal(sig) {}
  int signal;  ///< 0 for stop_at_step
};

struct RunSummary {
  long steps = 0;
  long particles = 0;
  long rebuilds = 0;
  double simulated_time = 0.0;
  double wall_time = 0.0;                  ///< whole run, s (set-up, steps, outputs)
  double step_wall_time = 0.0;             ///< the stepping loop, s (steps and the outputs inside it)
  double particle_steps_per_second = 0.0;  ///< particles * steps / step_wall_time
  int threads = 1;                         ///< the most the run used (OpenMP's maximum)
  std::vector<long> steps_by_threads;      ///< [k]: steps run at k threads (this process's)
  int frames = 0;
};

/// Prepare the output directory (refusing a previous run unless force), run, write outputs.
/// The case is set up before anything is written: a case that cannot be built leaves nothing.
/// Checkpoints (RUN_DIR/checkpoint.bin, replaced atomically) every outputs.checkpoint_interval
/// of simulated time and checkpoint_wall_interval of wall time, on SIGINT/SIGTERM (then
/// Interrupted is thrown) and at the end. A step that fails (NumericalError) writes the last
/// good state, at most 10 steps back, as the checkpoint and the series' last frame, and
/// failure.txt with the message, then rethrows.
RunSummary run_case(const io::Case& c, const RunOptions& o);

/// The output intervals of the case that are positive but below the step dt (history, frames,
/// checkpoints, each face's probe), as warnings naming the key: such a schedule serves every
/// step. `gransph check` and `gransph run` print them.
std::vector<std::string> interval_warnings(const io::Case& c, double dt);

/// Continue the run in run_dir from its checkpoint, bit for bit as if it had never stopped
/// (the same case file, unchanged, and its overrides are read back from the checkpoint; any
/// thread count). Histories, probes and the frame series are cut back to the checkpoint's.
RunSummary restart_run(const std::string& run_dir, RunOptions o);

/// Run the case to its end time in memory (no file written, no progress line): the readings of
/// every impedance face after every step, columns "time" then, per face, "<face>.normal_stress",
/// "<face>.shear_stress", "<face>.normal_velocity", "<face>.shear_velocity" (the probes' CSV
/// columns, Simulation::face_reading; a first row at t = 0). The model of the discrepancy
/// workflow's SPH tier. Throws NumericalError as a run would.
Table face_table(const io::Case& c);

}  // namespace gransph::solver
