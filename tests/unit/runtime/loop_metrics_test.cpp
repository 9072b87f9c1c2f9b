// The run metrics alone: each finished tick's statuses and flags land in the right counter,
// phase times that ran are averaged (those that did not are skipped), tracking error is split
// by segment.

#include "loop_metrics.hpp"

#include <gtest/gtest.h>

#include "loop_test_doubles.hpp"

namespace furrow::testing {
namespace {

struct Samples {
  rt::RunReport report;
  rt::LoopMetrics metrics{report};
  reference::ReferencePoint ref;
  rt::Measurement measurement;
  rt::Estimate estimate;
  rt::Command command;

  void add(const rt::TickRecord& tick, rt::BodyErrors error = {}) {
    metrics.add({tick, ref, measurement, estimate, command, nullptr, error});
  }
};

rt::TickRecord controlled_tick() {
  rt::TickRecord tick;
  tick.control_ran = true;
  return tick;
}

TEST(LoopMetrics, CountsEachFailureInItsOwnCounter) {
  Samples run;
  rt::TickRecord estimator_failed = controlled_tick();
  estimator_failed.est_status = rt::TickStatus::failed("diverged");
  estimator_failed.ctl_status = rt::TickStatus::failed("not run: no estimate");
  estimator_failed.fell_back = true;
  run.add(estimator_failed);
  rt::TickRecord controller_failed = controlled_tick();
  controller_failed.ctl_status = rt::TickStatus::failed("infeasible");
  controller_failed.ctl_prepare_status = rt::TickStatus::failed("prepare failed");
  controller_failed.fell_back = true;
  controller_failed.write_status = rt::TickStatus::failed("bus down");
  run.add(controller_failed);
  rt::TickRecord late = controlled_tick();
  late.phase_deadline_missed = true;
  late.overran = true;
  late.deadline_missed = true;
  run.add(late);

  const rt::RunReport& r = run.report;
  EXPECT_EQ(r.estimator_failures, 1u);
  EXPECT_EQ(r.controller_failures, 1u);  // Not counted when the estimator failed first.
  EXPECT_EQ(r.controller_prepare_failures, 1u);
  EXPECT_EQ(r.estimator_prepare_failures, 0u);
  EXPECT_EQ(r.fallbacks, 2u);
  EXPECT_EQ(r.faults, 1u);
  EXPECT_EQ(r.phase_deadline_misses, 1u);
  EXPECT_EQ(r.overruns, 1u);
  EXPECT_EQ(r.deadline_misses, 1u);
}

TEST(LoopMetrics, TheFinalTickCountsNoControlResults) {
  Samples run;
  rt::TickRecord final_tick;  // control_ran = false
  final_tick.est_status = rt::TickStatus::failed("never set on a final tick");
  run.add(final_tick);
  EXPECT_EQ(run.report.estimator_failures, 0u);
  EXPECT_EQ(run.report.fallbacks, 0u);
}

TEST(LoopMetrics, AveragesThePhasesThatRan) {
  Samples run;
  rt::TickRecord first = controlled_tick();
  first.read_us = 10.0;
  first.compute_us = 100.0;
  rt::TickRecord second = controlled_tick();
  second.read_us = 30.0;  // compute_us stays NaN: it did not run.
  run.add(first);
  run.add(second);
  EXPECT_EQ(run.report.timing.hw_read_us.mean(), 20.0);
  EXPECT_EQ(run.report.timing.hw_read_us.max(), 30.0);
  EXPECT_EQ(run.report.timing.tick_compute_us.count(), 1u);
  EXPECT_EQ(run.report.timing.jitter_us.count(), 0u);
}

TEST(LoopMetrics, TrackingErrorIsSplitBySegment) {
  Samples run;
  run.ref.segment = reference::Segment::straight;
  run.add(controlled_tick(), {0.1, 0.3});
  run.ref.segment = reference::Segment::curve;
  run.add(controlled_tick(), {0.5, std::numeric_limits<double>::quiet_NaN()});
  EXPECT_DOUBLE_EQ(run.report.tractor.straight().mean(), 0.1);
  EXPECT_DOUBLE_EQ(run.report.tractor.curve().mean(), 0.5);
  EXPECT_DOUBLE_EQ(run.report.tractor.all().mean(), 0.3);
  EXPECT_EQ(run.report.trailer.all().count(), 1u);  // The NaN was not measured.
}

}  // namespace
}  // namespace furrow::testing
