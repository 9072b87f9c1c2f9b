# tests/integration/sweep: `furrow sweep` end to end (cells, runs.csv, summaries, shards and
# merge, a crashing run, validation), and the same sweep through a real single-node Slurm.
if(FURROW_BUILD_TESTS)
  set(SWEEP_FIXTURE_DIR "${CMAKE_CURRENT_BINARY_DIR}/fixtures")
  furrow_add_plugin(fixture_crashing_hardware SOURCES fixtures/crashing_hardware.cpp
    OUTPUT_DIRECTORY "${SWEEP_FIXTURE_DIR}" NO_INSTALL)
  furrow_add_test(furrow_sweep_test SOURCES furrow_sweep_test.cpp sweep_files.cpp
    ../run/process.cpp TIMEOUT 300)
  target_include_directories(furrow_sweep_test PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/../run")
  target_compile_definitions(furrow_sweep_test PRIVATE
    FURROW_SWEEP_FIXTURE_DIR="${SWEEP_FIXTURE_DIR}")
  add_dependencies(furrow_sweep_test furrow_plugin_fixture_crashing_hardware)
endif()

# The envelope's bounds (3 of its 10 seeds, 216 runs, about a minute on 2 cores): ctest -L envelope.
furrow_add_test(envelope_bounds_test SOURCES envelope_bounds_test.cpp sweep_files.cpp
  ../run/process.cpp TIMEOUT 900 LABELS envelope)
if(TARGET envelope_bounds_test)
  target_include_directories(envelope_bounds_test PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/../run")
endif()

# The sweep through a real single-node Slurm (skipped unless root).
furrow_add_test(slurm_sweep_test SOURCES slurm_sweep_test.cpp sweep_files.cpp ../run/process.cpp
  TIMEOUT 300)
if(TARGET slurm_sweep_test)
  target_include_directories(slurm_sweep_test PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/../run")
endif()
