#pragma once
// The progress line of a run on stderr: "[ 12.3%] t = ... s  step n  ... steps/s  ETA ... s",
// redrawn in place on a terminal (every 0.25 s), one line per interval otherwise (logs).
#include <chrono>

namespace gransph::io {

class Progress {
 public:
  /// end_time: the run's end, s; interval: wall seconds between lines when stderr is no terminal.
  Progress(double end_time, double interval);
  /// Report time t at step `step`; `final`: always, and end the line.
  void update(double t, long step, bool final = false);

 private:
  using clock = std::chrono::steady_clock;
  double end_, interval_;
  bool tty_;
  clock::time_point start_, last_;
};

}  // namespace gransph::io
