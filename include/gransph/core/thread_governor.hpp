#pragma once
// The thread count of a run's steps, chosen by measuring them. Each step has barriers where the
// threads wait for one another; on a machine with other work a descheduled thread holds up the
// rest at every barrier, and a 2-thread run becomes slower than a 1-thread one (tools/README.md,
// "Threads on a busy machine"). The governor times a window of steps at the current count and
// one at the alternative (1 if it runs more, else the most it may use), keeps the faster, and
// tries again later: soon after a change, and ever less often while the choice stands. The
// results of a step do not depend on the thread count (core/parallel.hpp), so switching is free
// of any effect on the physics. Pure logic: the caller sets the count and reports the times.
#include <algorithm>
#include <vector>

namespace gransph {

class ThreadGovernor {
 public:
  struct Settings {
    int max_threads = 1;     ///< the most the run may use (CPUs of the process)
    int window = 10;         ///< steps timed at each count of a trial
    long first = 3;          ///< the first trial starts at this step (after the first, colder ones)
    long period = 500;       ///< steps from one trial to the next after a change
    long max_period = 8000;  ///< the longest gap between trials while the choice stands
    double margin = 0.05;    ///< the alternative must be faster by this fraction to be taken
  };

  explicit ThreadGovernor(Settings s)
      : s_(s), current_(std::max(1, s.max_threads)), next_trial_(s.first), gap_(s.period) {}

  /// The thread count for step k (counted from 0 for this governor).
  int threads_for(long k) const {
    if (s_.max_threads <= 1) return 1;
    return (k >= next_trial_ + s_.window && k < next_trial_ + 2 * s_.window) ? alternative() : current_;
  }

  /// The wall time of step k, s, run at threads_for(k); steps outside a trial are ignored.
  void record(long k, double seconds) {
    if (s_.max_threads <= 1 || k < next_trial_) return;
    if (k < next_trial_ + s_.window) {
      here_.push_back(seconds);
    } else if (k < next_trial_ + 2 * s_.window) {
      there_.push_back(seconds);
      if (k == next_trial_ + 2 * s_.window - 1) decide(k);
    }
  }

  int current() const { return current_; }
  /// Trials held and changes of count made so far.
  int trials() const { return trials_; }
  int changes() const { return changes_; }

 private:
  int alternative() const { return current_ > 1 ? 1 : s_.max_threads; }

  static double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
    std::nth_element(v.begin(), mid, v.end());
    return *mid;
  }

  void decide(long k) {
    ++trials_;
    // Medians: a step that rebuilds the neighbour lists or is preempted once does not decide.
    const bool faster = median(there_) < (1.0 - s_.margin) * median(here_);
    if (faster) {
      current_ = alternative();
      ++changes_;
      gap_ = s_.period;
    } else {
      gap_ = std::min(2 * gap_, s_.max_period);
    }
    here_.clear();
    there_.clear();
    next_trial_ = k + 1 + gap_;
  }

  Settings s_;
  int current_;
  long next_trial_;
  long gap_;
  int trials_ = 0, changes_ = 0;
  std::vector<double> here_, there_;
};

}  // namespace gransph
