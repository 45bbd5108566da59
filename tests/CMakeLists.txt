find_package(doctest REQUIRED)

# Unit tests: fast, against closed forms.
file(GLOB UNIT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
add_executable(unit_tests ${UNIT_SOURCES})
target_link_libraries(unit_tests PRIVATE gransph_lib doctest::doctest)
target_compile_definitions(unit_tests PRIVATE GRANSPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME unit COMMAND unit_tests)
set_tests_properties(unit PROPERTIES LABELS unit)

# Regression tests: small runs of the verification cases with stated tolerances. One ctest
# entry per doctest test case, so ctest's summary names each.
file(GLOB REG_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/regression/*.cpp)
add_executable(regression_tests ${REG_SOURCES})
target_link_libraries(regression_tests PRIVATE gransph_lib doctest::doctest)
target_compile_definitions(regression_tests PRIVATE GRANSPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           GRANSPH_BINARY="$<TARGET_FILE:gransph>")
# The full-disk fault injector (LD_PRELOAD) of the output-fault regression, without sanitizers.
add_library(full_disk MODULE ${CMAKE_CURRENT_SOURCE_DIR}/faults/full_disk.cpp)
target_compile_options(full_disk PRIVATE -fno-sanitize=all)
target_link_options(full_disk PRIVATE -fno-sanitize=all)
target_link_libraries(full_disk PRIVATE ${CMAKE_DL_LIBS})
target_compile_definitions(regression_tests PRIVATE GRANSPH_FULL_DISK="$<TARGET_FILE:full_disk>")
add_dependencies(regression_tests full_disk)

foreach(name rings_energy wave_speed rotation_objectivity threads_determinism copper_hugoniot powder_column
             plate_elastic_limit plate_granular_ss9402 cli_run cli_bad_overrides
             sector_pressurised_ring sector_spinning_ring contact_bars contact_rigid_anvil cylinder_short
             restart_bit_identical restart_sigterm run_dir_lock interval_below_step guard_non_finite guard_law_failure bad_inputs
             output_faults restart_checks_outputs restart_checks_inputs guard_plausibility
             face_table_matches_probes discover_sph_hidden_effect)
  add_test(NAME regression.${name} COMMAND regression_tests --test-case=${name})
  # Each run uses every core (OpenMP): PROCESSORS keeps ctest -j from oversubscribing them.
  set_tests_properties(regression.${name} PROPERTIES LABELS regression PROCESSORS 2)
endforeach()

# Benchmarks: built, never run by ctest (tools/bench runs them and prints their figures).
add_executable(bench_laws ${CMAKE_CURRENT_SOURCE_DIR}/bench/bench_laws.cpp)
target_link_libraries(bench_laws PRIVATE gransph_lib)
add_executable(discovery_study ${CMAKE_CURRENT_SOURCE_DIR}/bench/discovery_study.cpp)
target_link_libraries(discovery_study PRIVATE gransph_lib)
