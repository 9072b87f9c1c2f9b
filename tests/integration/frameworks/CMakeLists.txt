# tests/integration/frameworks: `furrow run` end to end for the NMHE + NMPC, EKF + NMPC and EKF + ISL-LMPC frameworks on the simulated wet figure-8.
furrow_add_test(framework_run_test SOURCES framework_run_test.cpp ../run/process.cpp TIMEOUT 900)
target_include_directories(framework_run_test PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/../run")
furrow_add_test(lmpc_learnt_traction_is_the_integral_action_test
  SOURCES lmpc_learnt_traction_is_the_integral_action_test.cpp ../run/process.cpp TIMEOUT 300)
target_include_directories(lmpc_learnt_traction_is_the_integral_action_test PRIVATE
  "${CMAKE_CURRENT_SOURCE_DIR}/../run")
