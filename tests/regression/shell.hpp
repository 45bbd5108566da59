#pragma once
// Running the gransph binary from the regression tests: a command's exit code and its merged
// stdout and stderr; comparing two run directories file by file.
#include <doctest/doctest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

#include "gransph/io/files.hpp"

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

inline std::string slurp(const std::filesystem::path& p) { return io::read_file(p.string()); }

/// Every file of run a is byte-identical in run b (checkpoint, histories, probes, frames, .pvd);
/// summary.json (wall times) aside. Returns the number of files compared.
inline int compare_runs(const std::filesystem::path& a, const std::filesystem::path& b) {
  int n = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(a)) {
    if (!e.is_regular_file()) continue;
    const auto rel = std::filesystem::relative(e.path(), a);
    if (rel == "summary.json") continue;
    CAPTURE(rel.string());
    REQUIRE(std::filesystem::exists(b / rel));
    CHECK(slurp(e.path()) == slurp(b / rel));
    ++n;
  }
  return n;
}

}  // namespace gransph::testing
