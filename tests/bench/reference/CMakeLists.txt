# tests/bench/reference: cost of sampling and building the figure-8 and CSV references.
furrow_add_benchmark(reference_bench
  SOURCES reference_bench.cpp
  LIBRARIES Furrow::reference)
