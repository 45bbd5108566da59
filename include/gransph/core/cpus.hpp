#pragma once
// How many CPUs this process may use: the CPUs of its affinity mask, bounded by a cgroup CPU
// quota (a container's `--cpus`, a batch system's limit), which OpenMP's default thread count
// does not see. A run with more threads than that is throttled at every barrier of a step.
#include <sched.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>

namespace gransph {

/// The CPUs a cgroup quota allows, floor(quota / period) and at least 1, from the text of
/// cgroup v2's cpu.max ("max 100000": no limit; "150000 100000": 1) or cgroup v1's
/// cpu.cfs_quota_us and cpu.cfs_period_us joined by a space ("-1 100000": no limit). nullopt
/// without a limit or for text that is neither.
inline std::optional<int> quota_cpus(const std::string& text) {
  std::istringstream in(text);
  std::string quota;
  double period = 0;
  if (!(in >> quota >> period) || !(period > 0) || quota == "max" || quota == "-1") return std::nullopt;
  try {
    std::size_t used = 0;
    const double q = std::stod(quota, &used);
    if (used != quota.size() || !(q > 0) || !std::isfinite(q)) return std::nullopt;
    return std::max(1, static_cast<int>(std::floor(q / period)));
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

/// The CPUs of the affinity mask, bounded by the cgroup quota where one is set (v2, then v1).
inline int available_cpus() {
  int n = 1;
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) n = std::max(1, CPU_COUNT(&set));
  auto read = [](const char* path) {
    std::ifstream f(path);
    std::string s;
    std::getline(f, s);
    return s;
  };
  std::optional<int> q = quota_cpus(read("/sys/fs/cgroup/cpu.max"));
  if (!q)
    q = quota_cpus(read("/sys/fs/cgroup/cpu/cpu.cfs_quota_us") + " " + read("/sys/fs/cgroup/cpu/cpu.cfs_period_us"));
  return q ? std::min(n, *q) : n;
}

}  // namespace gransph
