#pragma once
// A case file written by a test (or a benchmark): the text goes to a file under the temporary
// directory, since a case is read from a file (its errors name file:line), and is read back.
#include <filesystem>
#include <fstream>
#include <string>

#include "gransph/io/case_file.hpp"

namespace gransph::testing {

/// Write `text` to <temporary directory>/gransph_case_tests/<name>; returns its path.
inline std::string write_case(const std::string& name, const std::string& text) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "gransph_case_tests";
  std::filesystem::create_directories(dir);
  const std::filesystem::path p = dir / name;
  std::ofstream(p) << text;
  return p.string();
}

/// The case the text makes, read from the file write_case(name, text) writes.
inline io::Case read_case_text(const std::string& name, const std::string& text) {
  return io::read_case(write_case(name, text));
}

}  // namespace gransph::testing
