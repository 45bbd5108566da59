// The CPUs a cgroup quota allows (core/cpus.hpp): the default thread count must not exceed a
// container's --cpus, which OpenMP's own default does not see.
#include <doctest/doctest.h>

#include "gransph/core/cpus.hpp"

using gransph::quota_cpus;

TEST_CASE("quota_cpus: cgroup v2 cpu.max and v1 quota/period text") {
  CHECK(!quota_cpus("max 100000"));         // v2, no limit
  CHECK(!quota_cpus("-1 100000"));          // v1, no limit
  CHECK(quota_cpus("200000 100000") == 2);  // --cpus=2
  CHECK(quota_cpus("150000 100000") == 1);  // 1.5 CPUs: floor, a second thread would be throttled
  CHECK(quota_cpus("50000 100000") == 1);   // half a CPU: still one thread
  CHECK(quota_cpus("400000 100000\n") == 4);
  CHECK(!quota_cpus(""));  // no cgroup file
  CHECK(!quota_cpus("garbage"));
  CHECK(!quota_cpus("12x 100000"));
  CHECK(!quota_cpus("100000 0"));
  CHECK(gransph::available_cpus() >= 1);
}
