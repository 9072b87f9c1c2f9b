# tests/integration/run: the `furrow` binary end to end (CLI contract, run outputs, signals).
furrow_add_test(furrow_cli_test SOURCES furrow_cli_test.cpp process.cpp TIMEOUT 300)
# `furrow check` refuses what `furrow run` refuses before the first tick, with the same words.
furrow_add_test(furrow_check_refuses_what_run_refuses_test
  SOURCES furrow_check_refuses_what_run_refuses_test.cpp process.cpp TIMEOUT 300)
furrow_add_test(furrow_run_outputs_test SOURCES furrow_run_outputs_test.cpp process.cpp
  TIMEOUT 600)

# Real-time behaviour end to end: parallel preparations, watchdogs, scheduling.
if(FURROW_BUILD_TESTS)
  set(RUN_FIXTURE_DIR "${CMAKE_CURRENT_BINARY_DIR}/fixtures")
  furrow_add_plugin(fixture_stale_hardware SOURCES fixtures/stale_hardware.cpp
    OUTPUT_DIRECTORY "${RUN_FIXTURE_DIR}" NO_INSTALL)
  furrow_add_test(furrow_realtime_run_test SOURCES furrow_realtime_run_test.cpp process.cpp
    TIMEOUT 300)
  target_compile_definitions(furrow_realtime_run_test PRIVATE
    FURROW_RUN_FIXTURE_DIR="${RUN_FIXTURE_DIR}")
  add_dependencies(furrow_realtime_run_test furrow_plugin_fixture_stale_hardware)
endif()

# Outputs never lost or clobbered: used directories, symlinks, full disk, SIGINT at start-up.
furrow_add_test(furrow_run_output_safety_test
  SOURCES furrow_run_output_safety_test.cpp process.cpp TIMEOUT 300)
