# tests/integration/run: the `furrow` binary end to end (CLI contract, run outputs, signals).
furrow_add_test(furrow_cli_test SOURCES furrow_cli_test.cpp process.cpp TIMEOUT 300)
furrow_add_test(furrow_run_outputs_test SOURCES furrow_run_outputs_test.cpp process.cpp
  TIMEOUT 600)
