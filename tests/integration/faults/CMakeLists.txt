# tests/integration/faults: injected faults end to end (the sim's faults, the test-only faulty
# plugins): safe commands, fallbacks and safe stops within stated ticks, the log saying why.
if(FURROW_BUILD_TESTS)
  foreach(test sim_fault_run_test plugin_fault_run_test fallback_chain_run_test
      estimator_health_run_test)
    furrow_add_test(${test} SOURCES ${test}.cpp fault_run_support.cpp
      ${PROJECT_SOURCE_DIR}/tests/integration/run/process.cpp TIMEOUT 300 LABELS faults)
    target_include_directories(${test} PRIVATE ${PROJECT_SOURCE_DIR}/tests/integration/run)
    target_compile_definitions(${test} PRIVATE FURROW_TEST_PLUGIN_DIR="${FURROW_TEST_PLUGIN_DIR}")
    add_dependencies(${test} furrow furrow_plugin_sim furrow_plugin_ekf furrow_plugin_pure_pursuit
      furrow_plugin_lmpc
      furrow_plugin_faulty_controller furrow_plugin_faulty_estimator)
  endforeach()
endif()
