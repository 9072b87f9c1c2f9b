# tests/bench/nmpc: median prepare and feedback time of one RTI tick of the paper's NMPC.
furrow_add_benchmark(nmpc_bench SOURCES nmpc_bench.cpp LIBRARIES furrow_nmpc_core)
