# tests/bench/pure_pursuit: cost of one pure_pursuit feedback tick on the figure-8.
set(PURE_PURSUIT_SOURCE_DIR "${PROJECT_SOURCE_DIR}/examples/pure_pursuit/src")
furrow_add_benchmark(pure_pursuit_bench
  SOURCES
    pure_pursuit_bench.cpp
    "${PURE_PURSUIT_SOURCE_DIR}/pure_pursuit_controller.cpp"
    "${PURE_PURSUIT_SOURCE_DIR}/reference_path.cpp"
  LIBRARIES Furrow::runtime Furrow::reference)
if(TARGET pure_pursuit_bench)
  target_include_directories(pure_pursuit_bench PRIVATE "${PURE_PURSUIT_SOURCE_DIR}")
endif()
