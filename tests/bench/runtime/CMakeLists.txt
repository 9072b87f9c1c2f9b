# tests/bench/runtime: cost of handing a preparation to the worker thread, and what running
# two preparations concurrently saves against running them one after the other.
furrow_add_benchmark(preparation_worker_bench SOURCES preparation_worker_bench.cpp
  LIBRARIES Furrow::runtime Threads::Threads)
if(TARGET preparation_worker_bench)
  target_include_directories(preparation_worker_bench PRIVATE
    "${PROJECT_SOURCE_DIR}/core/runtime/src")
endif()
