#pragma once
// The p99 of a benchmark's repetitions, for ->ComputeStatistics("p99", furrow::bench::p99):
// nearest rank, the smallest repetition time that at least 99 % of the repetitions do not
// exceed (with fewer than 100 repetitions, the slowest). tests/bench/figures.py computes the
// same statistic for benchmarks that do not register it.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace furrow::bench {

inline double p99(const std::vector<double>& repetition_times) {
  if (repetition_times.empty()) return 0.0;
  std::vector<double> sorted(repetition_times);
  std::sort(sorted.begin(), sorted.end());
  const auto rank = static_cast<std::size_t>(std::ceil(0.99 * static_cast<double>(sorted.size())));
  return sorted[std::max<std::size_t>(rank, 1) - 1];
}

}  // namespace furrow::bench
