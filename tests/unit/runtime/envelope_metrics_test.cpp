// EnvelopeMetrics: what summary.json's after_start, left_track, steering_at_bound and estimation
// figures count, tick by tick.
#include "furrow/runtime/envelope_metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace furrow::runtime {
namespace {

using reference::Segment;

EnvelopeTick tick_at(double time_s, Segment segment, double error_m) {
  EnvelopeTick tick;
  tick.time_s = time_s;
  tick.segment = segment;
  tick.err_tractor_m = error_m;
  tick.err_trailer_m = error_m / 2.0;
  return tick;
}

TEST(EnvelopeMetrics, AfterStartCountsOnlyTicksFromTheSettleTimeOnPerSegment) {
  EnvelopeSettings settings;
  settings.settle_s = 10.0;
  EnvelopeMetrics metrics(settings);
  metrics.observe(tick_at(0.0, Segment::straight, 5.0));  // The start transient.
  metrics.observe(tick_at(9.8, Segment::curve, 5.0));
  metrics.observe(tick_at(10.0, Segment::straight, 0.2));
  metrics.observe(tick_at(10.2, Segment::straight, 0.4));
  metrics.observe(tick_at(10.4, Segment::curve, 0.1));
  const TrackingError& tractor = metrics.tractor_after_start();
  EXPECT_EQ(tractor.all().count(), 3u);
  EXPECT_DOUBLE_EQ(tractor.straight().mean(), 0.3);
  EXPECT_DOUBLE_EQ(tractor.straight().max(), 0.4);
  EXPECT_DOUBLE_EQ(tractor.curve().max(), 0.1);
  EXPECT_DOUBLE_EQ(metrics.trailer_after_start().straight().max(), 0.2);
  EXPECT_FALSE(metrics.left_track());  // 5 m happened before the settle time.
}

TEST(EnvelopeMetrics, LeavingTheTrackIsAnErrorAboveTheLimitAfterTheStart) {
  EnvelopeMetrics metrics;                                 // Defaults: 20 s settle, 1 m.
  metrics.observe(tick_at(20.0, Segment::straight, 1.0));  // At the limit is still on it.
  EXPECT_FALSE(metrics.left_track());
  EXPECT_TRUE(std::isnan(metrics.left_track_time_s()));
  metrics.observe(tick_at(30.0, Segment::curve, 1.01));
  metrics.observe(tick_at(40.0, Segment::curve, 3.0));
  EXPECT_TRUE(metrics.left_track());
  EXPECT_DOUBLE_EQ(metrics.left_track_time_s(), 30.0);
}

TEST(EnvelopeMetrics, TheTrailerAloneCanLeaveTheTrack) {
  EnvelopeMetrics metrics;
  EnvelopeTick tick = tick_at(25.0, Segment::straight, 0.1);
  tick.err_trailer_m = 1.5;
  metrics.observe(tick);
  EXPECT_TRUE(metrics.left_track());
}

TEST(EnvelopeMetrics, SteeringAtItsStopWithinTheSolverToleranceIsCounted) {
  EnvelopeSettings settings;
  settings.settle_s = 1.0;
  EnvelopeMetrics metrics(settings);
  const double tractor = settings.tractor_steer_limit_rad;
  const double trailer = settings.trailer_steer_limit_rad;
  const model::InputVector commands[] = {
      {tractor, 0.0, 50.0},  // before the settle time
      {-tractor + 0.5 * kSteerAtLimitToleranceRad, trailer, 50.0},
      {tractor - 2.0 * kSteerAtLimitToleranceRad, -trailer, 50.0},  // just inside: not at it
      {0.1, 0.0, 50.0}};
  double time_s = 0.0;
  for (const auto& command : commands) {
    EnvelopeTick tick = tick_at(time_s, Segment::straight, 0.0);
    tick.command = &command;
    metrics.observe(tick);
    time_s += 1.0;
  }
  metrics.observe(tick_at(time_s, Segment::straight, 0.0));  // The safe stop: no command.
  EXPECT_EQ(metrics.steering().ticks, 4u);
  EXPECT_EQ(metrics.steering().tractor, 2u);
  EXPECT_DOUBLE_EQ(metrics.steering().trailer_share(), 0.5);
  EXPECT_EQ(metrics.steering_after_start().ticks, 3u);
  EXPECT_DOUBLE_EQ(metrics.steering_after_start().tractor_share(), 1.0 / 3.0);
  EXPECT_TRUE(std::isnan(EnvelopeMetrics().steering().tractor_share()));
}

TEST(EnvelopeMetrics, EstimationErrorIsAgainstTheTruthOnlyWhenBothExist) {
  EnvelopeSettings settings;
  settings.settle_s = 5.0;
  EnvelopeMetrics metrics(settings);
  const model::ParameterVector truth(0.8, 0.7, 0.7, 0.0);
  const model::ParameterVector estimate(1.0, 0.65, 0.9, 0.3);
  EnvelopeTick tick = tick_at(0.0, Segment::straight, 0.0);
  tick.truth = &truth;
  metrics.observe(tick);  // No estimate: nothing to compare.
  tick.estimated = &estimate;
  metrics.observe(tick);
  tick.time_s = 6.0;
  tick.segment = Segment::curve;
  metrics.observe(tick);
  tick.truth = nullptr;
  metrics.observe(tick);  // No truth (a real vehicle): nothing either.
  const TrackingError& mu = metrics.estimation_error(0);
  EXPECT_EQ(mu.all().count(), 2u);
  EXPECT_NEAR(mu.straight().mean(), 0.2, 1e-12);
  EXPECT_NEAR(metrics.estimation_error(1).curve().mean(), 0.05, 1e-12);
  EXPECT_NEAR(metrics.estimation_error(2).all().max(), 0.2, 1e-12);
  EXPECT_EQ(metrics.estimation_error_after_start(0).all().count(), 1u);
  EXPECT_EQ(metrics.estimation_error_after_start(0).straight().count(), 0u);
}

TEST(EnvelopeMetrics, SettledEstimationWaitsTheSettleTimeAfterEveryChangeOfTheTruth) {
  EnvelopeSettings settings;
  settings.settle_s = 0.0;
  settings.estimation_settle_s = 10.0;
  EnvelopeMetrics metrics(settings);
  const model::ParameterVector dry(1.0, 1.0, 1.0, 0.0);
  const model::ParameterVector wet(0.7, 0.7, 0.7, 0.0);
  const model::ParameterVector estimate(0.9, 0.9, 0.9, 0.0);
  EnvelopeTick tick = tick_at(0.0, Segment::curve, 0.0);
  tick.estimated = &estimate;
  for (double t = 0.0; t < 40.0; t += 1.0) {
    tick.time_s = t;
    tick.truth = t < 20.0 ? &dry : &wet;  // The traction steps at t = 20 s.
    metrics.observe(tick);
  }
  // Counted: t = 0..19 (no change before) and t = 30..39; not 20..29.
  const TrackingError& mu = metrics.estimation_error_settled(0);
  EXPECT_EQ(mu.all().count(), 30u);
  EXPECT_NEAR(mu.curve().mean(), (20 * 0.1 + 10 * 0.2) / 30.0, 1e-12);
  EXPECT_EQ(metrics.estimation_error_after_start(0).all().count(), 40u);  // Negative control.
}

}  // namespace
}  // namespace furrow::runtime
