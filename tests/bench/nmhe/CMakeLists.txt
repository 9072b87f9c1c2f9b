# tests/bench/nmhe: cost of the NMHE's preparation and feedback phases (one RTI per sample).
furrow_add_benchmark(nmhe_bench SOURCES nmhe_bench.cpp LIBRARIES furrow_nmhe_core furrow_sim_core)
