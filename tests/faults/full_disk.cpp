// Fault injection for the output-fault regression (tests/regression/test_output_faults.cpp),
// loaded with LD_PRELOAD into the gransph binary: write(2) to a file whose path contains
// $GRANSPH_FULL_DISK_MATCH behaves as on a device that fills after $GRANSPH_FULL_DISK_BYTES
// bytes have gone to such files: the write that crosses the limit is short (it takes what
// fits), every later one fails with ENOSPC. Other writes pass through untouched.
#include <dlfcn.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace {
using WriteFn = ssize_t (*)(int, const void*, size_t);

WriteFn real_write() {
  static const auto f = reinterpret_cast<WriteFn>(dlsym(RTLD_NEXT, "write"));
  return f;
}

bool matches(int fd, const char* match) {
  char link[64], path[4096];
  std::snprintf(link, sizeof link, "/proc/self/fd/%d", fd);
  const ssize_t k = readlink(link, path, sizeof path - 1);
  if (k <= 0) return false;
  path[k] = '\0';
  return std::strstr(path, match) != nullptr;
}
}  // namespace

extern "C" ssize_t write(int fd, const void* buf, size_t n) {
  static const char* match = std::getenv("GRANSPH_FULL_DISK_MATCH");
  static long left = std::getenv("GRANSPH_FULL_DISK_BYTES") ? std::atol(std::getenv("GRANSPH_FULL_DISK_BYTES")) : 0;
  if (match == nullptr || fd <= 2 || n == 0 || !matches(fd, match)) return real_write()(fd, buf, n);
  if (left <= 0) {
    errno = ENOSPC;
    return -1;
  }
  const size_t take = n < static_cast<size_t>(left) ? n : static_cast<size_t>(left);
  const ssize_t w = real_write()(fd, buf, take);
  if (w > 0) left -= w;
  return w;
}
