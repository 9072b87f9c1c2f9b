// GnssOutageMetrics: a loss of the fix of at least gnss_outage_min_s is an outage; the loop has
// recovered when both bodies stay under gnss_recovered_m for gnss_recovery_hold_s; the outage
// and its recovery are left out of the after-start tracking, unless the recovery does not come
// within gnss_recovery_allowance_s.
#include <gtest/gtest.h>

#include <cmath>

#include "furrow/runtime/envelope_metrics.hpp"
#include "furrow/runtime/gnss_outage_metrics.hpp"

namespace furrow::runtime {
namespace {

constexpr double kPeriodS = 0.2;

/// Feeds ticks every 0.2 s over [from_s, to_s) with a fix or not and one error for both bodies.
void feed(GnssOutageMetrics& metrics, double from_s, double to_s, bool fix, double error_m) {
  for (double t = from_s; t < to_s - 1e-9; t += kPeriodS) metrics.observe(t, fix, error_m, error_m);
}

TEST(GnssOutageRecovery, TheRecoveryTimeRunsFromTheFixsReturnToTheFirstTickOfTheHeldRecovery) {
  GnssOutageMetrics metrics;  // min 1 s, allowance 15 s, 0.2 m held 2 s.
  feed(metrics, 0.0, 60.0, true, 0.05);
  feed(metrics, 60.0, 70.0, false, 1.5);  // Dead-reckoning drift during the outage.
  feed(metrics, 70.0, 76.0, true, 0.6);
  feed(metrics, 76.0, 90.0, true, 0.1);
  EXPECT_EQ(metrics.count(), 1u);
  EXPECT_EQ(metrics.unrecovered(), 0u);
  EXPECT_NEAR(metrics.worst_recovery_s(), 6.0, 1e-9);
  EXPECT_DOUBLE_EQ(metrics.max_m(), 1.5);
  EXPECT_FALSE(metrics.excluded());
}

TEST(GnssOutageRecovery, ADipUnderTheLimitShorterThanTheHoldIsNotARecovery) {
  GnssOutageMetrics metrics;
  feed(metrics, 0.0, 10.0, false, 1.0);
  feed(metrics, 10.0, 11.0, true, 0.1);  // 1 s under: less than the 2 s hold.
  feed(metrics, 11.0, 14.0, true, 0.5);
  feed(metrics, 14.0, 20.0, true, 0.1);
  EXPECT_NEAR(metrics.worst_recovery_s(), 4.0, 1e-9);
}

TEST(GnssOutageRecovery, AGapShorterThanTheMinimumIsNotAnOutage) {
  GnssOutageMetrics metrics;
  feed(metrics, 0.0, 10.0, true, 0.05);
  feed(metrics, 10.0, 10.8, false, 0.05);  // Four ticks: 0.6 s from the first to the last.
  feed(metrics, 10.8, 20.0, true, 0.05);
  EXPECT_EQ(metrics.count(), 0u);
  EXPECT_TRUE(std::isnan(metrics.worst_recovery_s()));
}

TEST(GnssOutageRecovery, NoRecoveryWithinTheAllowanceIsUnrecoveredAndEndsTheExclusion) {
  GnssOutageMetrics metrics;
  feed(metrics, 0.0, 10.0, false, 2.0);
  feed(metrics, 10.0, 25.0, true, 1.2);
  EXPECT_TRUE(metrics.excluded());
  feed(metrics, 25.0, 26.0, true, 1.2);  // Past the 15 s allowance.
  EXPECT_FALSE(metrics.excluded());
  EXPECT_EQ(metrics.count(), 1u);
  EXPECT_EQ(metrics.unrecovered(), 1u);
  EXPECT_TRUE(std::isnan(metrics.worst_recovery_s()));
}

TEST(GnssOutageRecovery, AFixLostAgainDuringTheRecoveryContinuesTheSameOutage) {
  GnssOutageMetrics metrics;
  feed(metrics, 0.0, 5.0, false, 1.0);
  feed(metrics, 5.0, 6.0, true, 0.8);
  feed(metrics, 6.0, 6.4, false, 0.8);  // Too short to be an outage of its own.
  feed(metrics, 6.4, 20.0, true, 0.1);
  EXPECT_EQ(metrics.count(), 1u);
  EXPECT_NEAR(metrics.worst_recovery_s(), 0.0, 1e-9);  // From the second return, at 6.4 s.
}

EnvelopeTick tick_at(double time_s, bool fix, double error_m) {
  EnvelopeTick tick;
  tick.time_s = time_s;
  tick.gnss_valid = fix;
  tick.err_tractor_m = error_m;
  tick.err_trailer_m = error_m;
  return tick;
}

TEST(GnssOutageRecovery, TheAfterStartTrackingAndLeftTrackLeaveOutTheOutageAndItsRecovery) {
  EnvelopeSettings settings;
  settings.settle_s = 0.0;
  EnvelopeMetrics metrics(settings);
  for (double t = 0.0; t < 10.0; t += kPeriodS) metrics.observe(tick_at(t, true, 0.1));
  // The gap's first second counts (it is not an outage until it lasts gnss_outage_min_s).
  for (double t = 10.0; t < 11.0; t += kPeriodS) metrics.observe(tick_at(t, false, 0.3));
  for (double t = 11.0; t < 20.0; t += kPeriodS) metrics.observe(tick_at(t, false, 1.8));
  for (double t = 20.0; t < 25.0; t += kPeriodS) metrics.observe(tick_at(t, true, 0.1));
  EXPECT_NEAR(metrics.tractor_after_start().all().max(), 0.3, 1e-12);
  EXPECT_FALSE(metrics.left_track());
  EXPECT_EQ(metrics.gnss_outages().count(), 1u);
  EXPECT_NEAR(metrics.gnss_outages().worst_recovery_s(), 0.0, 1e-9);
}

TEST(GnssOutageRecovery, NegativeControlAnUnrecoveredOutageLeavesTheTrack) {
  EnvelopeSettings settings;
  settings.settle_s = 0.0;
  EnvelopeMetrics metrics(settings);
  for (double t = 0.0; t < 1.0; t += kPeriodS) metrics.observe(tick_at(t, false, 0.3));
  for (double t = 1.0; t < 10.0; t += kPeriodS) metrics.observe(tick_at(t, false, 1.8));
  for (double t = 10.0; t < 30.0; t += kPeriodS) metrics.observe(tick_at(t, true, 1.5));
  EXPECT_TRUE(metrics.left_track());  // From the end of the 15 s allowance on.
  EXPECT_NEAR(metrics.left_track_time_s(), 25.1, 0.15);
  EXPECT_EQ(metrics.gnss_outages().unrecovered(), 1u);
}

}  // namespace
}  // namespace furrow::runtime
