// How a run ends: a stop request (SIGINT/SIGTERM) makes the next tick a safe stop that
// reaches the hardware and the log; a completed run and a hardware fault send one too.

#include <gtest/gtest.h>

#include "loop_test_doubles.hpp"

namespace furrow::testing {
namespace {

TEST(StopRequest, TheNextTickWritesASafeStopToTheHardwareAndLogsIt) {
  LoopDoubles doubles(10.0);
  std::atomic<bool> stop{false};
  doubles.hardware.stop_flag = &stop;
  doubles.hardware.stop_on_read = 6;  // The request arrives during tick 5's read (t = 1 s).
  rt::ControlLoop loop(quiet_settings(0.2, 10.0), doubles.participants());
  const rt::RunReport report = loop.run(log_path_for("stop_request"), stop);
  ASSERT_EQ(report.outcome, rt::RunOutcome::interrupted) << report.message;
  EXPECT_EQ(report.message, "interrupted by signal: safe stop sent");
  ASSERT_EQ(report.ticks, 6u);

  const auto& written = doubles.hardware.written;
  ASSERT_EQ(written.size(), 6u);  // One command per tick; the last is the safe stop.
  EXPECT_EQ(doubles.hardware.safe_stops, 1);
  EXPECT_EQ(written[4].mode, rt::CommandMode::run);
  EXPECT_EQ(written[5].mode, rt::CommandMode::safe_stop);
  EXPECT_EQ(written[5].input(model::input::hp), 0.0);
  EXPECT_EQ(written[5].input(model::input::delta_t), written[4].input(model::input::delta_t));
  EXPECT_EQ(written[5].input(model::input::delta_i), written[4].input(model::input::delta_i));
  EXPECT_EQ(doubles.estimator.feedbacks, 5);
  EXPECT_EQ(doubles.controller.feedbacks, 5);
  EXPECT_TRUE(report.safe_stop.sent);
  EXPECT_EQ(report.safe_stop.result.code, rt::TickCode::ok);

  const auto log = read_cells(log_path_for("stop_request"));
  ASSERT_EQ(log.size(), 7u);
  EXPECT_EQ(log.back()[column_of(log, "t")], "1");
  EXPECT_EQ(log.back()[column_of(log, "cmd_mode")], "1");
  EXPECT_EQ(log.back()[column_of(log, "cmd_hp")], "0");
  EXPECT_EQ(log.back()[column_of(log, "hw_result")], "0");  // The write succeeded.
  EXPECT_EQ(log.back()[column_of(log, "est_result")], "");  // Not run.
  EXPECT_EQ(log[5][column_of(log, "cmd_mode")], "0");
}

TEST(StopRequest, ACompletedRunSendsExactlyOneSafeStopAfterItsLastTick) {
  LoopDoubles doubles(2.0);
  rt::ControlLoop loop(quiet_settings(0.2, 2.0), doubles.participants());
  const std::atomic<bool> stop{false};
  const rt::RunReport report = loop.run(log_path_for("completed"), stop);
  ASSERT_EQ(report.outcome, rt::RunOutcome::completed) << report.message;
  EXPECT_EQ(report.message, "completed");
  ASSERT_EQ(report.ticks, 11u);
  const auto& written = doubles.hardware.written;
  ASSERT_EQ(written.size(), 12u);
  EXPECT_EQ(doubles.hardware.safe_stops, 1);
  EXPECT_EQ(written.back().mode, rt::CommandMode::safe_stop);
  EXPECT_EQ(written.back().input(model::input::hp), 0.0);
  EXPECT_EQ(written.back().input(model::input::delta_t), written[10].input(model::input::delta_t));
}

TEST(HardwareFault, ConsecutiveFailedWritesEndTheRunAndTheSafeStopIsStillTried) {
  LoopDoubles doubles(10.0);
  doubles.hardware.writes_fail_from = 3;  // Ticks 0-2 write; from tick 3 on, writes fail.
  rt::ControlLoop loop(quiet_settings(0.2, 10.0), doubles.participants());
  const std::atomic<bool> stop{false};
  const rt::RunReport report = loop.run(log_path_for("write_fault"), stop);
  ASSERT_EQ(report.outcome, rt::RunOutcome::fault) << report.message;
  // fault_tolerance_ticks = 5: ticks 3..7 fail, the run ends after tick 7.
  EXPECT_EQ(report.ticks, 8u);
  EXPECT_EQ(report.faults, 5u);
  EXPECT_EQ(report.message,
            "hardware write failed on 5 consecutive ticks: actuator bus down; "
            "safe stop failed: actuator bus down");
  EXPECT_EQ(doubles.hardware.safe_stops, 1);
  EXPECT_TRUE(report.safe_stop.sent);
  EXPECT_EQ(report.safe_stop.result.code, rt::TickCode::failed);
}

}  // namespace
}  // namespace furrow::testing
