#pragma once
// Running the gransph binary from the regression tests: a command's exit code and its merged
// stdout and stderr.
#include <doctest/doctest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace gransph::testing {

struct Result {
  int code;
  std::string out;
};

inline Result sh(const std::string& cmd) {
  std::array<char, 4096> buf{};
  std::string out;
  FILE* f = popen((cmd + " 2>&1").c_str(), "r");
  REQUIRE(f != nullptr);
  while (fgets(buf.data(), buf.size(), f)) out += buf.data();
  const int status = pclose(f);
  return {WEXITSTATUS(status), out};
}

inline std::string bin() { return GRANSPH_BINARY; }
inline std::string src() { return GRANSPH_SOURCE_DIR; }

}  // namespace gransph::testing
