// The thread governor's choices on a model machine whose step cost at each thread count is known:
// it must end at the faster count, follow a change of load within one trial period, and lose at
// most the stated share of the steps to trials while the choice stands.
#include <doctest/doctest.h>

#include <functional>

#include "gransph/core/thread_governor.hpp"

using gransph::ThreadGovernor;

namespace {

struct Outcome {
  long steps_at_1 = 0, steps_at_2 = 0;
  double seconds = 0;
  int final_count = 0;
};

/// `steps` steps of a run whose step at n threads costs cost(step, n) seconds; every 7th step
/// costs three times as much (a neighbour rebuild), which the medians must not mind.
Outcome simulate(long steps, const std::function<double(long, int)>& cost) {
  ThreadGovernor g({.max_threads = 2});
  Outcome o;
  for (long k = 0; k < steps; ++k) {
    const int n = g.threads_for(k);
    const double t = cost(k, n) * (k % 7 == 0 ? 3.0 : 1.0);
    g.record(k, t);
    o.seconds += t;
    (n == 1 ? o.steps_at_1 : o.steps_at_2) += 1;
  }
  o.final_count = g.current();
  return o;
}

}  // namespace

TEST_CASE("thread_governor_keeps_the_faster_count") {
  // Alone: 2 threads take 0.55 of the 1-thread step. Beside a busy process: 1.2 of it.
  const auto alone = [](long, int n) { return n == 2 ? 0.55 : 1.0; };
  const auto loaded = [](long, int n) { return n == 2 ? 1.2 : 1.0; };
  const long steps = 20000;
  const auto a = simulate(steps, alone);
  CHECK(a.final_count == 2);
  // The trials at 1 thread while 2 stand: a window of 10 steps per trial, the gaps doubling from
  // 500 to 8000 steps: 5 trials in 20,000 steps, 50 steps, a quarter of a percent of the run.
  CHECK(a.steps_at_1 <= 50);
  const auto l = simulate(steps, loaded);
  CHECK(l.final_count == 1);
  // It starts at 2 and leaves them after the first trial (step 23), then tries 2 rarely.
  CHECK(l.steps_at_2 <= 13 + 5 * 10);
  // The cost of the choice against always running the faster count: under 1%.
  CHECK(l.seconds <= 1.01 * steps * 1.0 * (1.0 + 2.0 / 7.0));
}

TEST_CASE("thread_governor_follows_a_change_of_load") {
  // Alone for 10,000 steps, then another process takes a core: 2 threads become slower.
  const auto cost = [](long k, int n) { return k < 10000 ? (n == 2 ? 0.55 : 1.0) : (n == 2 ? 1.3 : 1.0); };
  ThreadGovernor g({.max_threads = 2});
  long switched = -1;
  for (long k = 0; k < 30000; ++k) {
    const int n = g.threads_for(k);
    g.record(k, cost(k, n));
    if (k >= 10000 && switched < 0 && g.current() == 1) switched = k;
  }
  REQUIRE(switched > 0);
  // The gap between trials is at most max_period (8000) plus a trial's 20 steps.
  CHECK(switched - 10000 <= 8000 + 20);
  CHECK(g.current() == 1);
}

TEST_CASE("thread_governor_needs_a_clear_gain") {
  // Counts within the 5% margin of each other: no change at all.
  ThreadGovernor g({.max_threads = 2});
  for (long k = 0; k < 5000; ++k) g.record(k, g.threads_for(k) == 1 ? 1.0 : 0.97);
  CHECK(g.current() == 2);
  CHECK(g.changes() == 0);
  CHECK(g.trials() >= 3);
  // One thread allowed: never anything else, never a trial.
  ThreadGovernor one({.max_threads = 1});
  for (long k = 0; k < 1000; ++k) {
    CHECK(one.threads_for(k) == 1);
    one.record(k, 1.0);
  }
  CHECK(one.trials() == 0);
}
