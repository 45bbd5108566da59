cmake_minimum_required(VERSION 3.25)
project(gransph VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

option(GRANSPH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GRANSPH_NATIVE "Tune for the build machine (-march=native)" OFF)
option(GRANSPH_TESTS "Build the tests" ON)
option(GRANSPH_FUZZ "Build the libFuzzer targets of the readers (clang; tools/fuzz)" OFF)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nanoflann REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(toml11 REQUIRED)
find_package(CLI11 REQUIRED)
# NLopt's C library (Debian libnlopt-dev); nlopt.hpp is its header-only C++ wrapper.
find_package(NLopt REQUIRED)
find_package(VTK 9 REQUIRED COMPONENTS CommonCore CommonDataModel IOXML IOImage)

add_compile_options(-Wall -Wextra -Wpedantic)
if(GRANSPH_NATIVE)
  add_compile_options(-march=native)
endif()
if(GRANSPH_FUZZ)
  # Coverage instrumentation everywhere, the fuzzer's main only in the target below.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(GRANSPH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Lattice coordinates must round identically on every build (particle counts depend on it).
set_source_files_properties(src/particles/geometry.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
file(GLOB_RECURSE GRANSPH_SOURCES CONFIGURE_DEPENDS src/*.cpp)
list(FILTER GRANSPH_SOURCES EXCLUDE REGEX "/src/app/")
add_library(gransph_lib ${GRANSPH_SOURCES})
target_include_directories(gransph_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(gransph_lib PUBLIC GRANSPH_VERSION="${PROJECT_VERSION}")
target_link_libraries(gransph_lib PUBLIC Eigen3::Eigen nanoflann::nanoflann OpenMP::OpenMP_CXX toml11::toml11 NLopt::nlopt
                      VTK::CommonCore VTK::CommonDataModel VTK::IOXML VTK::IOImage)

add_executable(gransph src/app/main.cpp)
target_link_libraries(gransph PRIVATE gransph_lib CLI11::CLI11)

if(GRANSPH_FUZZ)
  # One libFuzzer target per reader, from one source (tests/fuzz/fuzz_readers.cpp).
  foreach(reader case experiment data override)
    add_executable(fuzz_${reader} tests/fuzz/fuzz_readers.cpp)
    target_link_libraries(fuzz_${reader} PRIVATE gransph_lib)
    target_link_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer)
    target_compile_definitions(fuzz_${reader} PRIVATE GRANSPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                               GRANSPH_FUZZ_READER="${reader}")
  endforeach()
endif()

if(GRANSPH_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
