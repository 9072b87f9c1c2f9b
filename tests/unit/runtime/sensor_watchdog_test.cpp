// SensorWatchdog: the age of the last fresh hardware data against run.sensor_timeout_s.

#include "sensor_watchdog.hpp"

#include <gtest/gtest.h>

namespace furrow::runtime {
namespace {

constexpr double kPeriod_s = 0.2;
const TickStatus kStale = TickStatus::degraded("no fresh packet");

TEST(SensorWatchdog, TripsOnTheFirstReadWhoseDataIsOlderThanTheTimeout) {
  SensorWatchdog watchdog(1.0, 0.0);
  int k = 0;
  for (; k * kPeriod_s < 2.0 - 1e-9; ++k) {
    EXPECT_FALSE(watchdog.observe(k * kPeriod_s, TickStatus::ok())) << k;
  }
  // Last fresh read at 1.8 s. At 2.8 s the data is 1.0 s old, which is not longer than the
  // timeout (0.2 * 14 - 0.2 * 9 differs from 1.0 by rounding only); at 3.0 s it is 1.2 s.
  for (; k <= 14; ++k) EXPECT_FALSE(watchdog.observe(k * kPeriod_s, kStale)) << k;
  EXPECT_NEAR(watchdog.age_s(), 1.0, 1e-12);
  EXPECT_TRUE(watchdog.observe(15 * kPeriod_s, kStale));
  EXPECT_NEAR(watchdog.age_s(), 1.2, 1e-12);
  EXPECT_EQ(watchdog.stale_reads(), 6u);
  EXPECT_EQ(watchdog.last_stale_message(), "no fresh packet");
}

TEST(SensorWatchdog, AFreshReadResetsTheAgeAndTheLongestGapIsKept) {
  SensorWatchdog watchdog(1.0, 0.0);
  EXPECT_FALSE(watchdog.observe(0.0, TickStatus::ok()));
  EXPECT_FALSE(watchdog.observe(0.5, TickStatus::failed("socket closed")));
  EXPECT_FALSE(watchdog.observe(0.9, TickStatus::failed("socket closed")));
  EXPECT_FALSE(watchdog.observe(1.0, TickStatus::ok()));
  EXPECT_EQ(watchdog.age_s(), 0.0);
  EXPECT_FALSE(watchdog.observe(1.6, kStale));
  EXPECT_DOUBLE_EQ(watchdog.age_s(), 0.6);
  EXPECT_DOUBLE_EQ(watchdog.longest_age_s(), 0.9);
  EXPECT_EQ(watchdog.stale_reads(), 3u);
  EXPECT_EQ(watchdog.last_stale_message(), "no fresh packet");
}

TEST(SensorWatchdog, ADriverThatNeverDeliversTripsOneTimeoutAfterTheStart) {
  SensorWatchdog watchdog(0.5, 10.0);
  EXPECT_FALSE(watchdog.observe(10.0, kStale));
  EXPECT_FALSE(watchdog.observe(10.5, kStale));
  EXPECT_TRUE(watchdog.observe(10.6, kStale));
  EXPECT_NEAR(watchdog.age_s(), 0.6, 1e-12);
}

}  // namespace
}  // namespace furrow::runtime
