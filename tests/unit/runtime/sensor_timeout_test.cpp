// The sensor watchdog in the loop: hardware that stops delivering fresh data gets a safe stop,
// the run ends with outcome sensor_timeout and says why; shorter gaps are ridden through.

#include <gtest/gtest.h>

#include "loop_test_doubles.hpp"

namespace furrow::testing {
namespace {

struct TimedOutRun {
  LoopDoubles doubles{10.0};
  rt::RunReport report;
  std::vector<std::vector<std::string>> log;
};

/// 0.2 s period, reads fresh before t = 2 s and stale after, timeout 1 s.
void run_until_timeout(TimedOutRun& run, rt::TickStatus stale_status, const std::string& name) {
  run.doubles.hardware.fresh_until_s = 2.0;
  run.doubles.hardware.stale_status = stale_status;
  rt::RunSettings settings = quiet_settings(0.2, 10.0);
  settings.sensor_timeout_s = 1.0;
  rt::ControlLoop loop(settings, run.doubles.participants());
  const std::atomic<bool> stop{false};
  run.report = loop.run(log_path_for(name), stop);
  run.log = read_cells(log_path_for(name));
}

double cell(const std::vector<std::vector<std::string>>& log, std::size_t row,
            const std::string& column) {
  const std::size_t index = column_of(log, column);
  EXPECT_NE(index, std::string::npos) << column;
  if (index == std::string::npos || log[row][index].empty()) return std::nan("");
  return std::stod(log[row][index]);
}

TEST(SensorTimeout, HardwareThatStopsDeliveringGetsASafeStopAndTheRunEndsSayingWhy) {
  TimedOutRun run;
  run_until_timeout(run, rt::TickStatus::degraded("no fresh packet"), "timeout_degraded");
  const rt::RunReport& report = run.report;
  ASSERT_EQ(report.outcome, rt::RunOutcome::sensor_timeout) << report.message;
  EXPECT_EQ(report.message,
            "no sensor data for 1.2 s (hardware 'test_udp': no fresh packet): safe stop sent");
  // Last fresh read at 1.8 s; at 3.0 s (tick 15) the data is 1.2 s old, past the 1 s timeout.
  ASSERT_EQ(report.ticks, 16u);
  EXPECT_DOUBLE_EQ(report.simulated_time_s, 3.0);
  EXPECT_EQ(report.stale_reads, 6u);
  EXPECT_NEAR(report.longest_sensor_gap_s, 1.2, 1e-12);

  // The safe stop is the last tick's command, written once: hydrostat 0, steering held.
  const auto& written = run.doubles.hardware.written;
  ASSERT_EQ(written.size(), 16u);
  EXPECT_EQ(run.doubles.hardware.safe_stops, 1);
  EXPECT_EQ(written.back().mode, rt::CommandMode::safe_stop);
  EXPECT_EQ(written.back().input(model::input::hp), 0.0);
  EXPECT_EQ(written.back().input(model::input::delta_t), written[14].input(model::input::delta_t));
  EXPECT_EQ(written.back().input(model::input::delta_i), written[14].input(model::input::delta_i));
  for (std::size_t k = 0; k < 15; ++k) {
    EXPECT_EQ(written[k].mode, rt::CommandMode::run) << k;
    EXPECT_EQ(written[k].input(model::input::hp), 50.0) << k;  // Degraded reads are usable.
  }
  EXPECT_TRUE(report.safe_stop.sent);
  EXPECT_EQ(report.safe_stop.result.code, rt::TickCode::ok);
  EXPECT_EQ(run.doubles.estimator.feedbacks, 15);  // Not on the final tick.

  // The log's last row is the safe stop, with the data's age.
  ASSERT_EQ(run.log.size(), 17u);
  EXPECT_EQ(cell(run.log, 16, "cmd_mode"), 1.0);
  EXPECT_EQ(cell(run.log, 16, "cmd_hp"), 0.0);
  EXPECT_NEAR(cell(run.log, 16, "sensor_age_s"), 1.2, 1e-9);
  EXPECT_TRUE(std::isnan(cell(run.log, 16, "ctl_result")));  // The controller did not run.
  EXPECT_NEAR(cell(run.log, 15, "sensor_age_s"), 1.0, 1e-9);
  EXPECT_EQ(cell(run.log, 10, "sensor_age_s"), 0.0);  // 1.8 s: fresh.
}

TEST(SensorTimeout, FailedReadsAreJudgedByTheTimeoutNotByTheWriteFaultTolerance) {
  TimedOutRun run;
  run_until_timeout(run, rt::TickStatus::failed("socket closed"), "timeout_failed");
  const rt::RunReport& report = run.report;
  ASSERT_EQ(report.outcome, rt::RunOutcome::sensor_timeout) << report.message;
  EXPECT_EQ(report.message,
            "no sensor data for 1.2 s (hardware 'test_udp': socket closed): safe stop sent");
  // Six failed reads (2.0 .. 3.0 s) outlast fault_tolerance_ticks = 5, which counts writes.
  ASSERT_EQ(report.ticks, 16u);
  EXPECT_EQ(report.faults, 6u);
  // 2.0 .. 2.8 s: no measurement, so no estimate: the fallback rolls the vehicle out.
  EXPECT_EQ(report.fallbacks, 5u);
  const auto& written = run.doubles.hardware.written;
  ASSERT_EQ(written.size(), 16u);
  for (std::size_t k = 10; k < 15; ++k) {
    EXPECT_EQ(written[k].input(model::input::hp), 0.0) << k;
    EXPECT_EQ(written[k].input(model::input::delta_t), written[9].input(model::input::delta_t));
  }
  EXPECT_EQ(written.back().mode, rt::CommandMode::safe_stop);
}

TEST(SensorTimeout, AGapShorterThanTheTimeoutIsRiddenThrough) {
  LoopDoubles doubles(4.0);
  doubles.hardware.fresh_until_s = 2.0;
  doubles.hardware.fresh_again_from_s = 2.8;
  rt::RunSettings settings = quiet_settings(0.2, 4.0);
  settings.sensor_timeout_s = 1.0;
  rt::ControlLoop loop(settings, doubles.participants());
  const std::atomic<bool> stop{false};
  const rt::RunReport report = loop.run(log_path_for("short_gap"), stop);
  ASSERT_EQ(report.outcome, rt::RunOutcome::completed) << report.message;
  EXPECT_EQ(report.ticks, 21u);
  // Stale at 2.0, 2.2, 2.4, 2.6 s; the oldest data was 2.6 - 1.8 = 0.8 s old.
  EXPECT_EQ(report.stale_reads, 4u);
  EXPECT_NEAR(report.longest_sensor_gap_s, 0.8, 1e-12);
  // Only the end-of-run safe stop.
  EXPECT_EQ(doubles.hardware.safe_stops, 1);
  EXPECT_EQ(doubles.hardware.written.size(), 22u);
}

}  // namespace
}  // namespace furrow::testing
