// How a run ends, alone: a stop request or stale data makes the tick final; consecutive
// failed writes up to the tolerance end the run with a fault naming the driver's message;
// whatever ended it, a safe stop goes out once and the message says how it went.

#include "run_termination.hpp"

#include <gtest/gtest.h>

#include "loop_test_doubles.hpp"

namespace furrow::testing {
namespace {

rt::RunSettings settings_with(std::uint64_t fault_tolerance_ticks,
                              std::uint64_t max_consecutive_failures = 10,
                              double max_fallback_share = 0.25) {
  rt::RunSettings settings = quiet_settings(0.2, 1.0);
  settings.fault_tolerance_ticks = fault_tolerance_ticks;
  settings.max_consecutive_failures = max_consecutive_failures;
  settings.max_fallback_share = max_fallback_share;
  return settings;
}

/// A tick that read fresh data and whose controller failed, so the hold command drove.
rt::TickRecord failed_control(std::string_view message = "qp infeasible") {
  rt::TickRecord tick;
  tick.control_ran = true;
  tick.ctl_status = rt::TickStatus::failed(message);
  tick.fell_back = true;
  tick.held = true;
  tick.command_source = -1;
  return tick;
}

TEST(RunTermination, AStopRequestOrStaleDataMakesTheTickFinal) {
  rt::RunTermination termination(settings_with(5), "test_udp");
  rt::RunReport report;
  EXPECT_FALSE(termination.final_tick_due(false, false, report));
  EXPECT_EQ(report.outcome, rt::RunOutcome::completed);
  EXPECT_TRUE(termination.final_tick_due(false, true, report));
  EXPECT_EQ(report.outcome, rt::RunOutcome::interrupted);
  EXPECT_TRUE(termination.final_tick_due(true, true, report));
  EXPECT_EQ(report.outcome, rt::RunOutcome::sensor_timeout);
}

TEST(RunTermination, ConsecutiveFailedWritesUpToTheToleranceEndTheRun) {
  rt::RunTermination termination(settings_with(3), "test_udp");
  rt::RunReport report;
  rt::TickRecord failed;
  failed.write_status = rt::TickStatus::failed("actuator bus down");
  rt::TickRecord ok;
  EXPECT_FALSE(termination.ends_after(failed, report));
  EXPECT_FALSE(termination.ends_after(failed, report));
  EXPECT_FALSE(termination.ends_after(ok, report));  // The count starts again.
  EXPECT_FALSE(termination.ends_after(failed, report));
  EXPECT_FALSE(termination.ends_after(failed, report));
  EXPECT_TRUE(termination.ends_after(failed, report));
  EXPECT_EQ(report.outcome, rt::RunOutcome::fault);
  EXPECT_EQ(report.message, "hardware write failed on 3 consecutive ticks: actuator bus down");
}

TEST(RunTermination, ConsecutiveTicksWithoutAUsableCommandEndTheRun) {
  rt::RunTermination termination(settings_with(5, 3), "test_udp");
  rt::RunReport report;
  rt::TickRecord ok;
  ok.control_ran = true;
  EXPECT_FALSE(termination.ends_after(failed_control(), report));
  EXPECT_FALSE(termination.ends_after(failed_control(), report));
  EXPECT_FALSE(termination.ends_after(ok, report));  // The negative control: the count restarts.
  EXPECT_FALSE(termination.ends_after(failed_control(), report));
  EXPECT_FALSE(termination.ends_after(failed_control(), report));
  EXPECT_TRUE(termination.ends_after(failed_control("non-finite command"), report));
  EXPECT_EQ(report.outcome, rt::RunOutcome::fault);
  EXPECT_EQ(report.message,
            "no usable command on 3 consecutive ticks (run.max_consecutive_failures; last: "
            "controller: non-finite command)");
}

TEST(RunTermination, TicksWithoutFreshDataAreLeftToTheSensorWatchdog) {
  rt::RunTermination termination(settings_with(5, 2), "test_udp");
  rt::RunReport report;
  rt::TickRecord stale = failed_control("not run: no estimate");
  stale.read_status = rt::TickStatus::failed("no fresh packet");
  for (int i = 0; i < 5; ++i) EXPECT_FALSE(termination.ends_after(stale, report));
  EXPECT_EQ(report.outcome, rt::RunOutcome::completed);
}

TEST(RunTermination, ACompletedRunAboveTheFallbackShareIsFlagged) {
  LoopDoubles doubles(1.0);
  rt::TickExecutor executor(
      quiet_settings(0.2, 1.0),
      {&doubles.hardware, &doubles.estimator, &doubles.controller, &doubles.reference}, nullptr);
  const rt::SensorWatchdog watchdog(1.0, 0.0);
  rt::RunTermination termination(settings_with(5, 10, 0.25), "test_udp");
  rt::RunReport at_limit;
  at_limit.ticks = 8;
  at_limit.fallbacks = 2;  // 25 %: not more than the limit.
  termination.finish(at_limit, executor, watchdog);
  EXPECT_EQ(at_limit.outcome, rt::RunOutcome::completed);
  rt::RunReport above;
  above.ticks = 8;
  above.fallbacks = 3;
  termination.finish(above, executor, watchdog);
  EXPECT_EQ(above.outcome, rt::RunOutcome::too_many_fallbacks);
  EXPECT_EQ(above.message,
            "3 of 8 ticks (37.5 %) used the fallback command, more than run.max_fallback_share = "
            "0.25; safe stop sent");
}

TEST(RunTermination, FinishSendsTheSafeStopUnlessATickDid) {
  LoopDoubles doubles(1.0);
  const rt::RunSettings settings = quiet_settings(0.2, 1.0);
  rt::TickExecutor executor(
      settings, {&doubles.hardware, &doubles.estimator, &doubles.controller, &doubles.reference},
      nullptr);
  const rt::SensorWatchdog watchdog(1.0, 0.0);
  rt::RunTermination termination(settings_with(5), "test_udp");

  rt::RunReport completed;
  termination.finish(completed, executor, watchdog);
  EXPECT_EQ(doubles.hardware.safe_stops, 1);
  EXPECT_TRUE(completed.safe_stop.sent);
  EXPECT_EQ(completed.message, "completed");

  rt::RunReport interrupted;
  interrupted.outcome = rt::RunOutcome::interrupted;
  interrupted.safe_stop = {true, rt::TickStatus::failed("bus down")};
  termination.finish(interrupted, executor, watchdog);
  EXPECT_EQ(doubles.hardware.safe_stops, 1);  // The final tick sent it already.
  EXPECT_EQ(interrupted.message, "interrupted by signal: safe stop failed: bus down");
}

TEST(RunTermination, ASensorTimeoutNamesTheDriverAndItsMessage) {
  LoopDoubles doubles(1.0);
  const rt::RunSettings settings = quiet_settings(0.2, 1.0);
  rt::TickExecutor executor(
      settings, {&doubles.hardware, &doubles.estimator, &doubles.controller, &doubles.reference},
      nullptr);
  rt::SensorWatchdog watchdog(1.0, 0.0);
  (void)watchdog.observe(1.5, rt::TickStatus::degraded("no fresh packet"));
  rt::RunTermination termination(settings_with(5), "test_udp");
  rt::RunReport report;
  report.outcome = rt::RunOutcome::sensor_timeout;
  termination.finish(report, executor, watchdog);
  EXPECT_EQ(report.message,
            "no sensor data for 1.5 s (hardware 'test_udp': no fresh packet): safe stop sent");
}

}  // namespace
}  // namespace furrow::testing
