#include "gransph/io/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace gransph::io {

Progress::Progress(double end_time, double interval)
    : end_(end_time), interval_(interval), tty_(isatty(STDERR_FILENO) != 0), start_(clock::now()), last_(start_) {}

void Progress::update(double t, long step, bool final) {
  const auto now = clock::now();
  const double since = std::chrono::duration<double>(now - last_).count();
  if (!final && since < (tty_ ? 0.25 : interval_)) return;
  last_ = now;
  const double wall = std::chrono::duration<double>(now - start_).count();
  const double frac = std::min(1.0, t / end_);
  const double rate = wall > 0 ? static_cast<double>(step) / wall : 0.0;
  const double eta = frac > 0 ? wall * (1.0 - frac) / frac : 0.0;
  char line[200];
  std::snprintf(line, sizeof line, "[%5.1f%%] t = %.4e s  step %ld  %.0f steps/s  ETA %.0f s", 100.0 * frac, t, step,
                rate, eta);
  if (tty_)
    std::fprintf(stderr, "\r%s   %s", line, final ? "\n" : "");
  else
    std::fprintf(stderr, "%s\n", line);
  std::fflush(stderr);
}

}  // namespace gransph::io
