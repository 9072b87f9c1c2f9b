// A plugin that fails, returns NaN with an ok status, overruns its deadline or throws
// (tests/support/plugins: faulty_controller, faulty_estimator), end to end through `furrow
// run`: the failed tick gets the fallback, no unsafe command reaches the vehicle, and the run
// completes. EKF / pure pursuit alongside, default scenario, 20 s at 0.2 s; faults at tick 50
// (t = 10 s) unless said otherwise. The fallback chain itself: fallback_chain_run_test.cpp.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "fault_run_support.hpp"

namespace furrow::testing {
namespace {

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

std::string faulty_controller(const std::string& plan) {
  return fault_config("ekf", "faulty_controller", plan + "\n");
}

TEST(PluginFaultRun, ANanCommandWithAnOkStatusIsReplacedByTheFallbackOnThatTick) {
  const FaultRun run =
      run_fault_config("controller_nan", faulty_controller("fault = \"nan\"\nstart_tick = 50"));
  ASSERT_EQ(run.process.exit_code, 0) << run.process.err;
  ASSERT_EQ(run.rows.size(), 101u);
  EXPECT_EQ(unsafe_commands(run), std::vector<std::string>{});
  EXPECT_EQ(run.times_where("fallback"), std::vector<double>{50 * 0.2});
  EXPECT_EQ(run.column("ctl_result")[50], 2.0);
  EXPECT_EQ(run.column("cmd_hp")[50], 0.0);
}

TEST(PluginFaultRun, AFailedStatusFallsBackOnEachFailedTickAndNoOther) {
  const FaultRun run = run_fault_config(
      "controller_fail", faulty_controller("fault = \"fail\"\nstart_tick = 50\ntick_count = 3"));
  ASSERT_EQ(run.process.exit_code, 0) << run.process.err;
  EXPECT_EQ(unsafe_commands(run), std::vector<std::string>{});
  EXPECT_EQ(run.times_where("fallback"), tick_times(10.0, 10.6));
  EXPECT_EQ(json_number(run.summary, {"controller_failures"}), 3.0);
}

TEST(PluginFaultRun, ANonFiniteEstimateWithAnOkStatusSkipsControlForThatTick) {
  const FaultRun run = run_fault_config(
      "estimator_inf",
      fault_config("faulty_estimator", "pure_pursuit", "", "fault = \"inf\"\nstart_tick = 50\n"));
  ASSERT_EQ(run.process.exit_code, 0) << run.process.err;
  EXPECT_EQ(unsafe_commands(run), std::vector<std::string>{});
  EXPECT_EQ(run.times_where("fallback"), std::vector<double>{50 * 0.2});
  EXPECT_EQ(run.column("est_result")[50], 2.0);
  EXPECT_EQ(json_number(run.summary, {"estimator_failures"}), 1.0);
}

TEST(PluginFaultRun, AFeedbackPastItsDeadlineIsReplacedByTheFallbackInRealtime) {
  // 1 s at 0.1 s in real time; the controller's feedback at tick 5 (0.5 s) takes 0.15 s.
  const FaultRun run = run_fault_config(
      "controller_sleep", faulty_controller("fault = \"sleep\"\nstart_tick = 5\nsleep_s = 0.15"),
      {"--set", "run.mode=realtime", "--set", "run.period_s=0.1", "--set", "run.duration_s=1.0"});
  ASSERT_EQ(run.process.exit_code, 0) << run.process.err;
  EXPECT_EQ(unsafe_commands(run), std::vector<std::string>{});
  EXPECT_EQ(run.times_where("phase_deadline_miss"), std::vector<double>{5 * 0.1});
  EXPECT_EQ(run.times_where("fallback"), std::vector<double>{5 * 0.1});
}

TEST(PluginFaultRun, AnExceptionInConfigureIsASetupErrorNamingThePlugin) {
  const FaultRun run = run_fault_config(
      "controller_configure_throw", faulty_controller("fault = \"throw\"\nhook = \"configure\""));
  EXPECT_EQ(run.process.exit_code, 5) << run.process.err;
  EXPECT_TRUE(contains(run.process.err,
                       "controller (faulty_controller): configure threw: injected exception in "
                       "configure call 0"))
      << run.process.err;
}

// The core contains the exception: a failed tick with the exception's text, one fallback tick.
TEST(PluginFaultRun, AnExceptionInFeedbackBecomesAFailedTickWithItsText) {
  const FaultRun run =
      run_fault_config("controller_throw", faulty_controller("fault = \"throw\"\nstart_tick = 50"));
  ASSERT_EQ(run.process.exit_code, 0) << run.process.err;
  ASSERT_EQ(run.rows.size(), 101u);
  EXPECT_EQ(unsafe_commands(run), std::vector<std::string>{});
  EXPECT_EQ(run.times_where("fallback"), std::vector<double>{50 * 0.2});
  EXPECT_EQ(run.column("ctl_result")[50], 2.0);
  EXPECT_TRUE(contains(everything_written(run), "injected exception in feedback call 50"));
}

// The same containment in the preparation hooks and in the estimator.
TEST(PluginFaultRun, AnExceptionInPrepareOrInTheEstimatorIsContained) {
  for (const auto& [name, config] :
       {std::pair{"controller_prepare_throw",
                  faulty_controller("fault = \"throw\"\nhook = \"prepare\"\nstart_tick = 50")},
        std::pair{"estimator_throw", fault_config("faulty_estimator", "pure_pursuit", "",
                                                  "fault = \"throw\"\nstart_tick = 50\n")}}) {
    SCOPED_TRACE(name);
    const FaultRun run = run_fault_config(name, config);
    EXPECT_EQ(run.process.exit_code, 0) << run.process.err;
    EXPECT_EQ(run.rows.size(), 101u);
    EXPECT_EQ(unsafe_commands(run), std::vector<std::string>{});
    EXPECT_TRUE(contains(everything_written(run), "injected exception in "));
  }
}

// A failed status's message reaches the outputs (events.csv, stderr).
TEST(PluginFaultRun, AFailedStatusMessageIsLogged) {
  const FaultRun run = run_fault_config("controller_fail_message",
                                        faulty_controller("fault = \"fail\"\nstart_tick = 50"));
  ASSERT_EQ(run.process.exit_code, 0) << run.process.err;
  EXPECT_TRUE(contains(everything_written(run), "injected failure in feedback"));
}

// `[controller.fallback]` names the next controller, which computes the failed tick's command
// instead of the hold command (hydrostat 0).
TEST(PluginFaultRun, TheFallbackControllerComputesTheFailedTicksCommand) {
  const FaultRun run = run_fault_config(
      "controller_chain", faulty_controller("fault = \"nan\"\nstart_tick = 50\n"
                                            "[controller.fallback]\ntype = \"pure_pursuit\""));
  ASSERT_EQ(run.process.exit_code, 0) << run.process.err;
  EXPECT_EQ(unsafe_commands(run), std::vector<std::string>{});
  EXPECT_EQ(run.times_where("fallback"), std::vector<double>{50 * 0.2});
  EXPECT_GT(run.column("cmd_hp")[50], 10.0);
}

// The core refuses a controller's out-of-range command with an ok status (1000 rad) like a
// non-finite one: the hold command is written, the vehicle never sees it (hw_bad_commands 0),
// and the refusal is logged with the value.
TEST(PluginFaultRun, AnOutOfRangeCommandNeverReachesTheVehicle) {
  const FaultRun run = run_fault_config(
      "controller_out_of_range", faulty_controller("fault = \"out_of_range\"\nstart_tick = 50"));
  ASSERT_EQ(run.process.exit_code, 0) << run.process.err;
  EXPECT_EQ(unsafe_commands(run), std::vector<std::string>{});
  EXPECT_EQ(run.times_where("fallback"), std::vector<double>{50 * 0.2});
  EXPECT_EQ(run.column("ctl_result")[50], 2.0);
  EXPECT_TRUE(contains(everything_written(run),
                       "command out of range: delta_t = 1000 outside [-0.6109, 0.6109] rad"));
}

}  // namespace
}  // namespace furrow::testing
