#pragma once
// The shipped files the program carries as text (the template sources of `gransph init`): the
// source cmake/embed_files.cmake generates defines the table, CMakeLists.txt lists the files.
#include <cstddef>
#include <string_view>

namespace gransph::io::detail {

struct EmbeddedFile {
  std::string_view path;  ///< relative to the repository, e.g. "cases/materials/copper.toml"
  std::string_view text;
};

extern const EmbeddedFile kEmbeddedFiles[];
extern const std::size_t kEmbeddedFileCount;

}  // namespace gransph::io::detail
