#pragma once
// One partition of the particles over the OpenMP threads, used by every per-particle loop:
// thread t of nt takes the contiguous block [n t / nt, n (t+1) / nt). Because the SPH passes,
// the material update and the integrator all use the same blocks, each particle's data stays in
// the cache of the core that last touched it. Results never depend on the partition (gather form).
#include <omp.h>

#include <algorithm>
#include <limits>
#include <utility>

#include "gransph/core/types.hpp"

namespace gransph {

/// This thread's block of [0, n); call inside a parallel region.
inline std::pair<Index, Index> thread_block(Index n) {
  const Index t = omp_get_thread_num(), nt = omp_get_num_threads();
  return {n * t / nt, n * (t + 1) / nt};
}

/// f(i) for i in [0, n), in parallel.
template <class F>
void parallel_for(Index n, F&& f) {
#pragma omp parallel
  {
    const auto [b, e] = thread_block(n);
    for (Index i = b; i < e; ++i) f(i);
  }
}

/// f(begin, end) on each thread's block of [0, n), in parallel.
template <class F>
void parallel_blocks(Index n, F&& f) {
#pragma omp parallel
  {
    const auto [b, e] = thread_block(n);
    f(b, e);
  }
}

/// f(begin, end) over chunks of [0, n) handed out to the threads as they finish (dynamic
/// schedule): for work whose cost per item varies a lot, like the material laws (a plastic
/// granular return costs ten elastic steps). Each item is still processed exactly once, alone,
/// so the results do not depend on the schedule.
template <class F>
void parallel_chunks(Index n, Index chunk, F&& f) {
  const Index nc = (n + chunk - 1) / chunk;
#pragma omp parallel for schedule(dynamic, 1)
  for (Index c = 0; c < nc; ++c) f(c * chunk, std::min(n, (c + 1) * chunk));
}

/// The largest value of g(i) over [0, n) (-inf when n = 0), in parallel.
template <class G>
double parallel_max(Index n, G&& g) {
  double out = -std::numeric_limits<double>::infinity();
#pragma omp parallel reduction(max : out)
  {
    const auto [b, e] = thread_block(n);
    for (Index i = b; i < e; ++i) out = std::max(out, g(i));
  }
  return out;
}

}  // namespace gransph
