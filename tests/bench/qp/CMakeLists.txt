# Benchmarks of the OCP QP solvers: the NMPC-shaped QP (N = 15) and scaling in N per backend.
furrow_add_benchmark(qp_bench SOURCES qp_bench.cpp LIBRARIES Furrow::ocp)
if(TARGET qp_bench)
  target_include_directories(qp_bench PRIVATE "${PROJECT_SOURCE_DIR}/tests/unit/qp")
endif()
