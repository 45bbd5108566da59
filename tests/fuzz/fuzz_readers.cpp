// libFuzzer targets for gransph's readers (tools/fuzz): any bytes given to a reader either read
// or fail with InputError. Anything else -- another exception, a crash, a sanitizer report, a
// hang -- is a defect of the reader. One source, one target per reader, chosen at compile time
// by GRANSPH_FUZZ_READER:
//   case        the bytes as a case file (cases/fuzz/input.toml)
//   experiment  the bytes as a discovery experiment TOML (cases/discovery/input.toml)
//   data        the bytes as a measurement CSV for the SS-9402 experiment's channels
//   override    the bytes as one --set override of cases/plate_impact/ss9402.toml
// Inputs are written into a scratch tree laid out like cases/ (links to the real cases/materials,
// cases/plate_impact and cases/discovery), so seeds naming files by their usual relative paths
// resolve.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "gransph/core/error.hpp"
#include "gransph/discovery/measurements.hpp"
#include "gransph/io/case_file.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path& scratch() {
  static const fs::path root = [] {
    const fs::path r = fs::temp_directory_path() / ("gransph_fuzz_" + std::to_string(::getpid()));
    fs::create_directories(r / "cases" / "fuzz");
    for (const char* d : {"materials", "plate_impact", "discovery", "cylinder_collapse", "point", "verification"}) {
      std::error_code ec;
      fs::create_directory_symlink(fs::path(GRANSPH_SOURCE_DIR) / "cases" / d, r / "cases" / d, ec);
    }
    return r;
  }();
  return root;
}

std::string write_input(const std::uint8_t* data, std::size_t size, const char* name) {
  const std::string path = (scratch() / "cases" / "fuzz" / name).string();
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string reader = GRANSPH_FUZZ_READER;
  try {
    if (reader == "case") {
      (void)gransph::io::read_case(write_input(data, size, "input.toml"));
    } else if (reader == "experiment") {
      (void)gransph::discovery::read_experiment(write_input(data, size, "experiment.toml"));
    } else if (reader == "data") {
      (void)gransph::discovery::read_measurements(write_input(data, size, "data.csv"),
                                                  {"normal_velocity", "transverse_velocity"});
    } else if (reader == "override") {
      const std::string set(reinterpret_cast<const char*>(data), size);
      (void)gransph::io::read_case((scratch() / "cases" / "plate_impact" / "ss9402.toml").string(), {set});
    } else {
      std::abort();  // a target built with an unknown reader
    }
  } catch (const gransph::InputError&) {
    // The expected way for bad input to fail.
  }
  return 0;
}
