cmake_minimum_required(VERSION 3.25)
project(gransph VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
include(GNUInstallDirs)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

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
# No errno from the math library (nothing reads it): lets square roots vectorise; no result changes.
add_compile_options(-fno-math-errno)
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
# The SPH passes assume no floating-point traps (nothing in gransph enables them), so that the
# pair loops' selects if-convert and the loops vectorise; IEEE results are unchanged.
set(_passes_options -fno-trapping-math)
# The pair loops vectorise over pairs (kBatch in passes.cpp): AVX2 holds four doubles a register
# where x86-64's baseline SSE2 holds two. -mavx2 enables no FMA, so every operation rounds as
# with SSE2 and the results are bit for bit the same (tools/compare_builds; it needs Eigen's
# alignment fixed, GRANSPH_EIGEN_ABI below); the rings run 1.08x faster at one thread
# (tools/README.md, Performance). AUTO: on where the compiler accepts -mavx2 and the
# build machine runs it (the binary then needs an AVX2 CPU, as every x86-64 CPU since 2013 has).
set(GRANSPH_AVX2 AUTO CACHE STRING "Compile the SPH passes for AVX2: AUTO (if the build machine has it), ON, OFF")
set_property(CACHE GRANSPH_AVX2 PROPERTY STRINGS AUTO ON OFF)
if(NOT GRANSPH_AVX2 MATCHES "^(AUTO|ON|OFF)$")
  message(FATAL_ERROR "GRANSPH_AVX2 is '${GRANSPH_AVX2}'; it must be AUTO, ON or OFF")
endif()
if(GRANSPH_AVX2 STREQUAL AUTO AND NOT GRANSPH_NATIVE)
  include(CheckCXXSourceRuns)
  set(CMAKE_REQUIRED_FLAGS -mavx2)
  check_cxx_source_runs("int main() { __builtin_cpu_init(); return __builtin_cpu_supports(\"avx2\") ? 0 : 1; }"
                        GRANSPH_BUILD_MACHINE_HAS_AVX2)
  unset(CMAKE_REQUIRED_FLAGS)
  set(_avx2 OFF)
  if(GRANSPH_BUILD_MACHINE_HAS_AVX2)
    set(_avx2 ON)
  endif()
elseif(GRANSPH_AVX2 STREQUAL ON)
  set(_avx2 ON)
else()
  set(_avx2 OFF)
endif()
if(_avx2)
  list(APPEND _passes_options -mavx2)
endif()
message(STATUS "gransph: SPH passes compiled for AVX2: ${_avx2}")
set_source_files_properties(src/sph/passes.cpp PROPERTIES COMPILE_OPTIONS "${_passes_options}")

# Three static libraries, so that a program using the solver links only what it uses:
#   gransph::core       particles, neighbours, kernels, SPH passes, materials, boundaries, contact,
#                       the Simulation and its checkpoints, the point driver's run; Eigen,
#                       nanoflann and OpenMP only.
#   gransph::io         the case reader (toml11), the VTK writer and reader, render, the band
#                       analysis and the Runner (run_case, restart_run: VTK frames).
#   gransph::discovery  the discrepancy workflow (NLopt; reads experiments through io).
# io/case_file.hpp (the Case struct) is a header core's sources include; its reader functions
# are in io's case_file.cpp.
file(GLOB GRANSPH_CORE_SOURCES CONFIGURE_DEPENDS
     src/boundary/*.cpp src/contact/*.cpp src/materials/*.cpp src/neighbors/*.cpp src/particles/*.cpp src/sph/*.cpp)
list(APPEND GRANSPH_CORE_SOURCES
     src/io/binary.cpp src/io/files.cpp
     src/solver/checkpoint.cpp src/solver/diagnostics.cpp src/solver/face_table.cpp src/solver/point_run.cpp
     src/solver/nonlocal.cpp src/solver/setup.cpp src/solver/simulation.cpp src/solver/table.cpp)
set(GRANSPH_IO_SOURCES
    src/analysis/bands.cpp src/io/case_file.cpp src/io/checkpoint_file.cpp src/io/json.cpp src/io/progress.cpp
    src/io/render.cpp src/io/run_dir.cpp src/io/templates.cpp src/io/toml_reader.cpp src/io/toml_writer.cpp
    src/io/vtk_writer.cpp src/solver/run.cpp)
file(GLOB GRANSPH_DISCOVERY_SOURCES CONFIGURE_DEPENDS src/discovery/*.cpp)
# Every source of src/ (but the program's) in exactly one library: a new file in a directory
# the lists above name one by one stops the configuration instead of going unbuilt.
file(GLOB_RECURSE _all_sources CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} src/*.cpp)
list(FILTER _all_sources EXCLUDE REGEX "^src/app/")
set(_assigned ${GRANSPH_CORE_SOURCES} ${GRANSPH_IO_SOURCES} ${GRANSPH_DISCOVERY_SOURCES})
list(TRANSFORM _assigned REPLACE "^${CMAKE_CURRENT_SOURCE_DIR}/" "")
foreach(f IN LISTS _all_sources)
  set(_in ${_assigned})
  list(FILTER _in INCLUDE REGEX "^${f}$")
  list(LENGTH _in _n)
  if(NOT _n EQUAL 1)
    message(FATAL_ERROR "${f} is in ${_n} of gransph's libraries, not one (CMakeLists.txt: GRANSPH_*_SOURCES)")
  endif()
endforeach()

set(GRANSPH_INCLUDE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)

add_library(gransph_core ${GRANSPH_CORE_SOURCES})
add_library(gransph::core ALIAS gransph_core)
set_target_properties(gransph_core PROPERTIES EXPORT_NAME core)
target_include_directories(gransph_core PUBLIC ${GRANSPH_INCLUDE})
# Public headers include Eigen (core/types.hpp) and omp.h (core/parallel.hpp); nanoflann only
# neighbor_list.cpp.
target_link_libraries(gransph_core PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX PRIVATE nanoflann::nanoflann)
# Eigen aligns a fixed-size matrix to the widest vector register it is compiled for: a 2x2
# (32 bytes) to 16 bytes with SSE2 and to 32 with AVX. passes.cpp alone may be compiled for AVX2
# (GRANSPH_AVX2 above), so every translation unit, and every program built on the library,
# fixes the alignment at SSE2's 16: one layout of every Eigen member in all of them. (Without
# it the AVX2 object disagreed with the rest about where a MatD may lie, and the SiC cylinder's
# histories changed from step 199.) SSE2 objects are unchanged: 16 is already their value.
set(GRANSPH_EIGEN_ABI EIGEN_MAX_STATIC_ALIGN_BYTES=16)
target_compile_definitions(gransph_core PUBLIC ${GRANSPH_EIGEN_ABI})

# The shipped files `gransph init` prints templates from (src/io/templates.cpp), carried in the
# library as text; the source is regenerated when one of them changes.
set(GRANSPH_EMBEDDED
    cases/materials/sic_text_mu_cv.toml cases/materials/al2o3_text_mu_cv.toml cases/materials/copper.toml
    cases/materials/steel_4340_johnson_cook.toml cases/plate_impact/hampden_steel.toml
    cases/plate_impact/ss9402.toml cases/cylinder_collapse/sic.toml cases/point/al2o3_compaction.toml
    cases/verification/taylor_bar.toml)
set(_embedded_cpp ${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_files.cpp)
list(TRANSFORM GRANSPH_EMBEDDED PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/ OUTPUT_VARIABLE _embedded_paths)
add_custom_command(
  OUTPUT ${_embedded_cpp}
  COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR} -DOUT=${_embedded_cpp} "-DFILES=${GRANSPH_EMBEDDED}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_files.cmake
  DEPENDS ${_embedded_paths} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_files.cmake
  COMMENT "Embedding the template sources of gransph init"
  VERBATIM)

add_library(gransph_io ${GRANSPH_IO_SOURCES} ${_embedded_cpp})
target_include_directories(gransph_io PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src/io)
add_library(gransph::io ALIAS gransph_io)
set_target_properties(gransph_io PROPERTIES EXPORT_NAME io)
target_include_directories(gransph_io PUBLIC ${GRANSPH_INCLUDE})
# The version is written to summaries and checkpoints (run.cpp) and printed by the program.
target_compile_definitions(gransph_io PRIVATE GRANSPH_VERSION="${PROJECT_VERSION}")
# io/toml_reader.hpp includes toml.hpp; no public header includes VTK's.
target_link_libraries(gransph_io PUBLIC gransph_core toml11::toml11
                      PRIVATE VTK::CommonCore VTK::CommonDataModel VTK::IOXML VTK::IOImage)

add_library(gransph_discovery ${GRANSPH_DISCOVERY_SOURCES})
add_library(gransph::discovery ALIAS gransph_discovery)
set_target_properties(gransph_discovery PROPERTIES EXPORT_NAME discovery)
target_include_directories(gransph_discovery PUBLIC ${GRANSPH_INCLUDE})
# discovery/*.hpp include core's solver/table.hpp; the sources read cases and experiments (io).
target_link_libraries(gransph_discovery PUBLIC gransph_core PRIVATE gransph_io NLopt::nlopt)

add_executable(gransph src/app/main.cpp)
# The commit the program is built from, for --version ("unknown" outside a git checkout); the
# configuration reruns when HEAD or the index changes, so it stays current.
execute_process(COMMAND git -C ${CMAKE_CURRENT_SOURCE_DIR} describe --always --dirty --abbrev=12
                OUTPUT_VARIABLE GRANSPH_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
execute_process(COMMAND git -C ${CMAKE_CURRENT_SOURCE_DIR} rev-parse --absolute-git-dir
                OUTPUT_VARIABLE _git_dir OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT GRANSPH_COMMIT)
  set(GRANSPH_COMMIT unknown)
endif()
if(_git_dir AND EXISTS "${_git_dir}/HEAD")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${_git_dir}/HEAD" "${_git_dir}/index")
endif()
target_compile_definitions(gransph PRIVATE GRANSPH_VERSION="${PROJECT_VERSION}" GRANSPH_COMMIT="${GRANSPH_COMMIT}")
# main.cpp includes no VTK header (frames and pictures go through io/).
target_link_libraries(gransph PRIVATE gransph_core gransph_io gransph_discovery CLI11::CLI11)

# gransph3: the same sources built in 3D (GRANSPH_DIM=3, core/types.hpp): its own core and io
# libraries, and the program without the discrepancy workflow (whose experiments are 2D).
# Either program hands a case of the other dimension to the other (src/app/main.cpp).
option(GRANSPH_3D "Build gransph3, the 3D program" ON)
if(GRANSPH_3D)
  add_library(gransph_core3 ${GRANSPH_CORE_SOURCES})
  add_library(gransph_io3 ${GRANSPH_IO_SOURCES} ${_embedded_cpp})
  foreach(t gransph_core3 gransph_io3)
    target_compile_definitions(${t} PUBLIC GRANSPH_DIM=3)
    target_include_directories(${t} PUBLIC ${GRANSPH_INCLUDE})
  endforeach()
  target_link_libraries(gransph_core3 PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX PRIVATE nanoflann::nanoflann)
  target_compile_definitions(gransph_core3 PUBLIC ${GRANSPH_EIGEN_ABI})
  target_include_directories(gransph_io3 PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src/io)
  target_compile_definitions(gransph_io3 PRIVATE GRANSPH_VERSION="${PROJECT_VERSION}")
  target_link_libraries(gransph_io3 PUBLIC gransph_core3 toml11::toml11
                        PRIVATE VTK::CommonCore VTK::CommonDataModel VTK::IOXML VTK::IOImage)
  add_executable(gransph3 src/app/main.cpp)
  target_compile_definitions(gransph3 PRIVATE GRANSPH_VERSION="${PROJECT_VERSION}" GRANSPH_COMMIT="${GRANSPH_COMMIT}")
  target_link_libraries(gransph3 PRIVATE gransph_core3 gransph_io3 CLI11::CLI11)
endif()

# cmake --install BUILD --prefix P: the libraries, the headers, the program, and the package
# files of find_package(gransph) (P/lib/cmake/gransph).
include(CMakePackageConfigHelpers)
set(GRANSPH_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/gransph)
install(TARGETS gransph_core gransph_io gransph_discovery EXPORT gransphTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS gransph RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(GRANSPH_3D)
  install(TARGETS gransph3 RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
install(DIRECTORY include/gransph DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT gransphTargets NAMESPACE gransph:: FILE gransphTargets.cmake DESTINATION ${GRANSPH_CMAKE_DIR})
configure_package_config_file(cmake/gransphConfig.cmake.in ${PROJECT_BINARY_DIR}/gransphConfig.cmake
                              INSTALL_DESTINATION ${GRANSPH_CMAKE_DIR})
# 0.x: a new minor version may break the interface.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/gransphConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/gransphConfig.cmake ${PROJECT_BINARY_DIR}/gransphConfigVersion.cmake
        DESTINATION ${GRANSPH_CMAKE_DIR})

if(GRANSPH_FUZZ)
  # One libFuzzer target per reader, from one source (tests/fuzz/fuzz_readers.cpp).
  foreach(reader case experiment data override)
    add_executable(fuzz_${reader} tests/fuzz/fuzz_readers.cpp)
    target_link_libraries(fuzz_${reader} PRIVATE gransph_core gransph_io gransph_discovery)
    target_link_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer)
    target_compile_definitions(fuzz_${reader} PRIVATE GRANSPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                               GRANSPH_FUZZ_READER="${reader}")
  endforeach()
endif()

if(GRANSPH_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
