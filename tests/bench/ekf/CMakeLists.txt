# tests/bench/ekf: cost of one EKF feedback (prediction with AutoDiff Jacobian + gated updates).
furrow_add_benchmark(ekf_bench SOURCES ekf_bench.cpp LIBRARIES furrow_ekf_core)
