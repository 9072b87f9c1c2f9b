// How a run ends, alone: a stop request or stale data makes the tick final; consecutive
// failed writes up to the tolerance end the run with a fault naming the driver's message;
// whatever ended it, a safe stop goes out once and the message says how it went.

#include "run_termination.hpp"

#include <gtest/gtest.h>

#include "loop_test_doubles.hpp"

namespace furrow::testing {
namespace {

TEST(RunTermination, AStopRequestOrStaleDataMakesTheTickFinal) {
  rt::RunTermination termination(5, "test_udp");
  rt::RunReport report;
  EXPECT_FALSE(termination.final_tick_due(false, false, report));
  EXPECT_EQ(report.outcome, rt::RunOutcome::completed);
  EXPECT_TRUE(termination.final_tick_due(false, true, report));
  EXPECT_EQ(report.outcome, rt::RunOutcome::interrupted);
  EXPECT_TRUE(termination.final_tick_due(true, true, report));
  EXPECT_EQ(report.outcome, rt::RunOutcome::sensor_timeout);
}

TEST(RunTermination, ConsecutiveFailedWritesUpToTheToleranceEndTheRun) {
  rt::RunTermination termination(3, "test_udp");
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

TEST(RunTermination, FinishSendsTheSafeStopUnlessATickDid) {
  LoopDoubles doubles(1.0);
  const rt::RunSettings settings = quiet_settings(0.2, 1.0);
  rt::TickExecutor executor(
      settings, {&doubles.hardware, &doubles.estimator, &doubles.controller, &doubles.reference},
      nullptr);
  const rt::SensorWatchdog watchdog(1.0, 0.0);
  rt::RunTermination termination(5, "test_udp");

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
  rt::RunTermination termination(5, "test_udp");
  rt::RunReport report;
  report.outcome = rt::RunOutcome::sensor_timeout;
  termination.finish(report, executor, watchdog);
  EXPECT_EQ(report.message,
            "no sensor data for 1.5 s (hardware 'test_udp': no fresh packet): safe stop sent");
}

}  // namespace
}  // namespace furrow::testing
