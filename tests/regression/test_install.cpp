// The installed package: `cmake --install` of this build into a temporary prefix, then a
// project outside the tree (tests/install/) that finds it with find_package(gransph), links
// gransph::core alone, and checks one Anand-Gu update against the elastic closed form (its
// main.cpp states the tolerance). The program must link neither VTK nor NLopt.
#include <doctest/doctest.h>
#include <unistd.h>

#include "shell.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string>

namespace fs = std::filesystem;

using namespace gransph::testing;

namespace {
std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}
}  // namespace

TEST_CASE("install_find_package") {
  const fs::path prefix = fs::temp_directory_path() / ("gransph_install_" + std::to_string(getpid()));
  const fs::path outside = prefix / "outside-build";
  fs::remove_all(prefix);
  const std::string cmake = GRANSPH_CMAKE;

  auto r = sh(cmake + " --install " + GRANSPH_BUILD_DIR + " --prefix " + prefix.string());
  CAPTURE(r.out);
  REQUIRE(r.code == 0);
  CHECK(fs::exists(prefix / "bin" / "gransph"));
  CHECK(fs::exists(prefix / "include" / "gransph" / "materials" / "anand_gu.hpp"));
  const fs::path config = prefix / GRANSPH_INSTALL_LIBDIR / "cmake" / "gransph";
  CHECK(fs::exists(config / "gransphConfig.cmake"));
  CHECK(fs::exists(config / "gransphConfigVersion.cmake"));
  CHECK(fs::exists(config / "gransphTargets.cmake"));
  for (const char* lib : {"libgransph_core.a", "libgransph_io.a", "libgransph_discovery.a"})
    CHECK(fs::exists(prefix / GRANSPH_INSTALL_LIBDIR / lib));

  // Found through CMAKE_PREFIX_PATH, as a user would; the cache then names the prefix's copy.
  r = sh(cmake + " -S " + src() + "/tests/install -B " + outside.string() + " -DCMAKE_BUILD_TYPE=Release" +
         " -DCMAKE_CXX_COMPILER=" + GRANSPH_CXX_COMPILER + " -DCMAKE_PREFIX_PATH=" + prefix.string());
  CAPTURE(r.out);
  REQUIRE(r.code == 0);
  CHECK(slurp(outside / "CMakeCache.txt").find("gransph_DIR:PATH=" + config.string()) != std::string::npos);
  r = sh(cmake + " --build " + outside.string() + " -j1");
  CAPTURE(r.out);
  REQUIRE(r.code == 0);

  const std::string program = (outside / "anand_gu_step").string();
  r = sh(program);
  CAPTURE(r.out);
  CHECK(r.code == 0);
  CHECK(r.out.find("anand_gu_step: ok") != std::string::npos);

  // The link line names core's archive (and OpenMP's runtime, core's one shared dependency)
  // and none of io's, discovery's, VTK's or NLopt's; nor does the program load them.
  const std::string link = lower(slurp(outside / "CMakeFiles" / "anand_gu_step.dir" / "link.txt"));
  CAPTURE(link);
  CHECK(link.find("libgransph_core.a") != std::string::npos);
  CHECK(link.find("omp.so") != std::string::npos);  // libgomp.so (GCC) or libomp.so (clang)
  for (const char* absent : {"libgransph_io", "libgransph_discovery", "vtk", "nlopt"})
    CHECK(link.find(absent) == std::string::npos);
  r = sh("ldd " + program);
  CAPTURE(r.out);
  REQUIRE(r.code == 0);
  CHECK(lower(r.out).find("vtk") == std::string::npos);
  CHECK(lower(r.out).find("nlopt") == std::string::npos);
  fs::remove_all(prefix);
}
