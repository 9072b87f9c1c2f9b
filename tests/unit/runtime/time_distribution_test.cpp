// TimeDistribution: the mean and max exactly, the percentiles within the histogram's 0.5 %,
// whatever the run's length, and without allocating.

#include <gtest/gtest.h>

#include <cmath>

#include "allocation_counter.hpp"
#include "furrow/runtime/run_metrics.hpp"

namespace furrow::runtime {
namespace {

TEST(TimeDistribution, GivesTheMedianAndTheNinetyNinthPercentileOfATail) {
  // 980 ticks at 16 us and 20 at 60 to 99 us: the shape of the RTI's feedback times.
  TimeDistribution times;
  for (int i = 0; i < 980; ++i) times.add(16.0);
  for (int i = 0; i < 20; ++i) times.add(60.0 + 2.0 * i);
  EXPECT_EQ(times.count(), 1000u);
  EXPECT_DOUBLE_EQ(times.max(), 98.0);
  EXPECT_NEAR(times.mean(), (980 * 16.0 + 20 * 79.0) / 1000.0, 1e-12);
  EXPECT_NEAR(times.p50(), 16.0, 0.005 * 16.0);
  // The 990th smallest: the 10th of the tail, 78 us.
  EXPECT_NEAR(times.p99(), 78.0, 0.005 * 78.0);
  EXPECT_NEAR(times.percentile(1.0), 98.0, 0.005 * 98.0);
}

TEST(TimeDistribution, KeepsTimesOutsideItsRangeInTheEndBins) {
  TimeDistribution times;
  times.add(0.0);
  times.add(1e9);  // 1000 s
  EXPECT_LE(times.percentile(0.5), TimeDistribution::kLowest_us * 1.01);
  EXPECT_DOUBLE_EQ(times.percentile(1.0), 1e9);  // clamped to the max seen
}

TEST(TimeDistribution, IsNanWhenEmpty) {
  const TimeDistribution times;
  EXPECT_TRUE(std::isnan(times.p50()));
  EXPECT_TRUE(std::isnan(times.mean()));
  EXPECT_TRUE(std::isnan(times.max()));
}

TEST(TimeDistribution, AddsWithoutAllocating) {
  TimeDistribution times;
  const long allocations = furrow::testing::allocations_during([&] {
    for (int i = 0; i < 100000; ++i) times.add(1.0 + 0.01 * i);
  });
  EXPECT_EQ(allocations, 0);
  EXPECT_GT(furrow::testing::allocations_of_an_eigen_temporary(), 0);  // negative control
}

}  // namespace
}  // namespace furrow::runtime
