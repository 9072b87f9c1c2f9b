# tests/integration/estimation: `furrow run` closed loops that hold the estimators to what the
# controllers need from them (GNSS dropouts).
furrow_add_test(estimation_dropout_recovery_test SOURCES estimation_dropout_recovery_test.cpp
  ../run/process.cpp TIMEOUT 300)
target_include_directories(estimation_dropout_recovery_test PRIVATE
  "${CMAKE_CURRENT_SOURCE_DIR}/../run")
