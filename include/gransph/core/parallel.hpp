#pragma once
// One partition of the particles over the OpenMP threads, used by every per-particle loop:
// thread t of nt takes the contiguous block [n t / nt, n (t+1) / nt). Because the SPH passes,
// the material update and the integrator all use the same blocks, each particle's data stays in
// the cache of the core that last touched it. Results never depend on the partition (gather form).
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <limits>
#include <utility>
#include <vector>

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

/// f(begin, end) over chunks of [0, n), balanced as the threads finish: for work whose cost
/// per item varies a lot, like the material laws (a plastic granular return costs ten elastic
/// steps). Each thread first takes the chunks of its own block (thread_block's, so that the
/// particles' data is in its cache from the passes), in order; then it helps the others, taking
/// their next chunks. (OpenMP's dynamic schedule handed the chunks out round-robin, so that at
/// 2 threads half of each thread's chunks had been touched by the other core in the passes: the
/// elastic rings' material update took 10% of the step at 2 threads against 4% at 1.) Each item
/// is processed exactly once, alone, so the results do not depend on the schedule.
template <class F>
void parallel_chunks(Index n, Index chunk, F&& f) {
  const Index nc = (n + chunk - 1) / chunk;
  struct alignas(64) Range {  // one cache line each: the counters are written by every thread
    std::atomic<Index> next{0};
    Index end = 0;
  };
  std::vector<Range> ranges(static_cast<std::size_t>(std::max(1, omp_get_max_threads())));
#pragma omp parallel
  {
    const int nt = omp_get_num_threads(), t = omp_get_thread_num();
#pragma omp single
    for (int u = 0; u < nt; ++u) {
      ranges[static_cast<std::size_t>(u)].next.store(nc * u / nt, std::memory_order_relaxed);
      ranges[static_cast<std::size_t>(u)].end = nc * (u + 1) / nt;
    }
    // (the single's barrier publishes the ranges)
    for (int k = 0; k < nt; ++k) {
      Range& r = ranges[static_cast<std::size_t>((t + k) % nt)];
      for (Index c = r.next.fetch_add(1, std::memory_order_relaxed); c < r.end;
           c = r.next.fetch_add(1, std::memory_order_relaxed))
        f(c * chunk, std::min(n, (c + 1) * chunk));
    }
  }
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
