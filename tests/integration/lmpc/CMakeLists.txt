# tests/integration/lmpc: `furrow run configs/ekf_lmpc.toml` end to end (EKF + ISL-LMPC on the simulated vehicle).
furrow_add_test(lmpc_run_test SOURCES lmpc_run_test.cpp ../run/process.cpp TIMEOUT 600)
target_include_directories(lmpc_run_test PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/../run")
