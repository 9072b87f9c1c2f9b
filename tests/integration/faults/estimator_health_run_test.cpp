// An estimator that reports itself unhealthy (feedback failed or non-finite, or degraded while
// the measurement carries a valid GNSS fix: its innovation test refused the fix) for
// run.estimator_unhealthy_ticks consecutive ticks ends the run with a safe stop, exit code 6 and
// the reason; dead reckoning through a GNSS dropout and short outlier bursts do not.
// Default scenario, 20 s at 0.2 s (101 ticks), run.estimator_unhealthy_ticks = 25 (its
// default).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "fault_run_support.hpp"

namespace furrow::testing {
namespace {

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

std::string degraded_estimator(int tick_count) {
  return fault_config(
      "faulty_estimator", "pure_pursuit", "",
      "fault = \"degrade\"\nstart_tick = 50\ntick_count = " + std::to_string(tick_count) + "\n");
}

TEST(EstimatorHealthRun, TwentyFiveDegradedTicksWithAFixEndInASafeStopAndExitCode6) {
  const FaultRun run = run_fault_config("unhealthy_stop", degraded_estimator(100));
  ASSERT_EQ(run.process.exit_code, 6) << run.process.err;
  EXPECT_EQ(unsafe_commands(run), std::vector<std::string>{});
  // Ticks 50 .. 74 are the 25: the run ends after tick 74 (14.8 s).
  ASSERT_EQ(run.rows.size(), 75u);
  EXPECT_EQ(run.column("est_result")[74], 1.0);
  EXPECT_TRUE(
      contains(run.process.err,
               "estimator unhealthy on 25 consecutive ticks (run.estimator_unhealthy_ticks; "
               "last: injected degraded feedback); safe stop sent"))
      << run.process.err;
  EXPECT_TRUE(contains(run.summary, "\"outcome\": \"fault\"")) << run.summary;
  EXPECT_EQ(json_number(run.summary, {"safe_stop", "result"}), 0.0);
  EXPECT_EQ(json_number(run.summary, {"estimator_health", "longest_unhealthy_ticks"}), 25.0);
}

TEST(EstimatorHealthRunNegativeControl, TwentyFourDegradedTicksDoNotStopTheRun) {
  const FaultRun run = run_fault_config("unhealthy_short", degraded_estimator(24));
  ASSERT_EQ(run.process.exit_code, 0) << run.process.err;
  EXPECT_EQ(run.rows.size(), 101u);
  EXPECT_EQ(json_number(run.summary, {"estimator_health", "longest_unhealthy_ticks"}), 24.0);
}

TEST(EstimatorHealthRun, ZeroTicksNeverStopsForIt) {
  const FaultRun run = run_fault_config("unhealthy_off", degraded_estimator(100),
                                        {"--set", "run.estimator_unhealthy_ticks=0"});
  ASSERT_EQ(run.process.exit_code, 0) << run.process.err;
  EXPECT_EQ(run.rows.size(), 101u);
}

TEST(EstimatorHealthRun, AFrozenGnssTheEkfKeepsRejectingEndsTheRun) {
  // The sim's fault injection: the GNSS positions frozen (valid flag still true) from 10 s on,
  // while the vehicle drives away from them; the EKF's innovation gate refuses the fixes (and
  // restarting from one does not help for long), so it reports degraded with a valid fix.
  const FaultRun run = run_fault_config(
      "unhealthy_frozen_gnss",
      fault_config("ekf", "pure_pursuit",
                   "[hardware.faults]\nsensors = [ { start_s = 10.0, duration_s = 10.0, "
                   "channel = \"gnss\", mode = \"frozen\" } ]\n"));
  ASSERT_EQ(run.process.exit_code, 6) << run.process.err;
  EXPECT_EQ(unsafe_commands(run), std::vector<std::string>{});
  EXPECT_TRUE(contains(run.process.err, "estimator unhealthy on 25 consecutive ticks"))
      << run.process.err;
  EXPECT_LT(run.rows.size(), 101u);
}

TEST(EstimatorHealthRunNegativeControl, ADropoutAndShortOutlierBurstsAreNotIllHealth) {
  const FaultRun run = run_fault_config(
      "healthy_gnss_faults",
      fault_config("ekf", "pure_pursuit",
                   "[hardware.gnss]\ndropouts = [ { start_s = 5.0, duration_s = 10.0 } ]\n"
                   "outliers = [ { start_s = 16.0, duration_s = 0.6, offset_m = 2.0 } ]\n"));
  ASSERT_EQ(run.process.exit_code, 0) << run.process.err;
  EXPECT_EQ(run.rows.size(), 101u);
  EXPECT_LT(json_number(run.summary, {"estimator_health", "longest_unhealthy_ticks"}), 25.0);
}

}  // namespace
}  // namespace furrow::testing
