// libFuzzer target for the case reader (tools/fuzz): any bytes given as a case file either read
// into a Case or fail with InputError. Anything else -- another exception, a crash, a sanitizer
// report, a hang -- is a defect of the reader. The input is written to a case file in a
// scratch directory laid out like cases/ (cases/fuzz/input.toml beside a link to the real
// cases/materials), so seeds that name material files by their usual relative paths resolve.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "gransph/core/error.hpp"
#include "gransph/io/case_file.hpp"

namespace fs = std::filesystem;

namespace {
std::string scratch_case() {
  static const std::string path = [] {
    const fs::path root = fs::temp_directory_path() / ("gransph_fuzz_" + std::to_string(::getpid()));
    fs::create_directories(root / "cases" / "fuzz");
    std::error_code ec;
    fs::create_directory_symlink(fs::path(GRANSPH_SOURCE_DIR) / "cases" / "materials", root / "cases" / "materials", ec);
    return (root / "cases" / "fuzz" / "input.toml").string();
  }();
  return path;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = scratch_case();
  {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    (void)gransph::io::read_case(path);
  } catch (const gransph::InputError&) {
    // The expected way for bad input to fail.
  }
  return 0;
}
