# tests/bench/lmpc: the ISL-LMPC's tick phases (prepare, feedback) on the paper's problem.
furrow_add_benchmark(lmpc_bench SOURCES lmpc_bench.cpp LIBRARIES furrow_lmpc_core Furrow::reference)
