# tests/bench/sweep: `furrow sweep` throughput on the envelope (runs per second per core).
furrow_add_benchmark(sweep_bench SOURCES sweep_bench.cpp)
if(TARGET sweep_bench)
  target_compile_definitions(sweep_bench PRIVATE FURROW_BINARY="$<TARGET_FILE:furrow>")
  add_dependencies(sweep_bench furrow)
endif()
