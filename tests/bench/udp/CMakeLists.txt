# tests/bench/udp: cost of the wire codec and of one udp driver read() over loopback.
furrow_add_benchmark(udp_bench SOURCES udp_bench.cpp LIBRARIES furrow_udp_core)
