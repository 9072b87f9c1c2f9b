# tests/bench/nmpc: median prepare and feedback time of one RTI tick of the paper's NMPC.
furrow_add_benchmark(nmpc_bench SOURCES nmpc_bench.cpp LIBRARIES furrow_nmpc_core)
if(TARGET nmpc_bench)
  # The closed-loop plant and references of the nmpc unit tests.
  target_include_directories(nmpc_bench PRIVATE "${PROJECT_SOURCE_DIR}/tests/unit/nmpc")
endif()
