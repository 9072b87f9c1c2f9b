// Containment at the plugin boundary: an exception thrown by any tick hook (hardware read and
// write, estimator and controller feedback and prepare, serial or on the worker thread,
// diagnostics) becomes a failed status of that phase whose message names the instance, its
// type, the hook and the exception's text; the run goes on (the fallback covers a failed
// controller), the message lands in events.csv and the run's event counts, and nothing
// non-finite reaches the hardware. A run without faults has no events (the negative control).

#include <gtest/gtest.h>

#include "loop_test_doubles.hpp"

namespace furrow::testing {
namespace {

struct ContainedRun {
  LoopDoubles doubles{10.0};
  rt::RunReport report;
  std::vector<std::vector<std::string>> log, events;
};

/// 11 ticks of 0.2 s (t = 0 .. 2 s) after `script` set up the doubles.
template <class Script>
ContainedRun run_contained(const std::string& name, Script&& script, bool parallel = false) {
  ContainedRun run;
  script(run.doubles);
  rt::RunSettings settings = quiet_settings(0.2, 2.0);
  settings.parallel_prepare = parallel;
  rt::ControlLoop loop(settings, run.doubles.participants());
  const std::atomic<bool> stop{false};
  run.report = loop.run(log_path_for(name), stop);
  run.log = read_cells(log_path_for(name));
  run.events = read_cells(events_path_for(name));
  return run;
}

/// The events file's rows after the header, as "t|plugin|phase|status|message".
std::vector<std::string> event_rows(const ContainedRun& run) {
  std::vector<std::string> rows;
  for (std::size_t i = 1; i < run.events.size(); ++i) {
    std::string row;
    for (const auto& cell : run.events[i]) row += (row.empty() ? "" : "|") + cell;
    rows.push_back(row);
  }
  return rows;
}

void expect_only_finite_commands(const ContainedRun& run) {
  for (const rt::Command& command : run.doubles.hardware.written) {
    EXPECT_TRUE(command.input.allFinite());
  }
}

TEST(PluginContainment, ARunWithoutFaultsHasNoEvents) {
  const ContainedRun run = run_contained("contain_none", [](LoopDoubles&) {});
  ASSERT_EQ(run.report.outcome, rt::RunOutcome::completed) << run.report.message;
  EXPECT_EQ(run.report.events.count, 0u);
  EXPECT_TRUE(run.report.events.kinds.empty());
  ASSERT_EQ(run.events.size(), 1u);
  EXPECT_EQ(run.events[0], (std::vector<std::string>{"t", "plugin", "phase", "status", "message"}));
}

TEST(PluginContainment, AThrowInControllerFeedbackFailsThatTickWithTheFallback) {
  const ContainedRun run = run_contained(
      "contain_ctl_feedback", [](LoopDoubles& d) { d.controller.throw_in_feedback = 4; });
  ASSERT_EQ(run.report.outcome, rt::RunOutcome::completed) << run.report.message;
  EXPECT_EQ(run.report.ticks, 11u);
  EXPECT_EQ(run.report.controller_failures, 1u);
  EXPECT_EQ(run.report.fallbacks, 1u);
  EXPECT_EQ(event_rows(run),
            (std::vector<std::string>{"0.8|controller|feedback|failed|\"controller (test_ctl): "
                                      "feedback threw: injected throw in feedback\""}));
  EXPECT_EQ(run.log[5][column_of(run.log, "ctl_result")], "2");
  EXPECT_EQ(run.log[5][column_of(run.log, "fallback")], "1");
  // The half-written NaN never left the core: the fallback holds the last steering, HP 0.
  const auto& written = run.doubles.hardware.written;
  EXPECT_EQ(written[4].input(model::input::hp), 0.0);
  EXPECT_EQ(written[4].input(model::input::delta_t), written[3].input(model::input::delta_t));
  expect_only_finite_commands(run);
}

TEST(PluginContainment, AThrowInEstimatorFeedbackFailsTheEstimateAndSkipsControl) {
  const ContainedRun run = run_contained("contain_est_feedback",
                                         [](LoopDoubles& d) { d.estimator.throw_in_feedback = 2; });
  ASSERT_EQ(run.report.outcome, rt::RunOutcome::completed) << run.report.message;
  EXPECT_EQ(run.report.estimator_failures, 1u);
  EXPECT_EQ(run.report.fallbacks, 1u);
  EXPECT_EQ(run.doubles.controller.feedbacks, 10);
  EXPECT_EQ(event_rows(run),
            (std::vector<std::string>{"0.4|estimator|feedback|failed|\"estimator (test_est): "
                                      "feedback threw: injected throw in feedback\""}));
  expect_only_finite_commands(run);
}

TEST(PluginContainment, ThrowsInEitherPreparationAreContainedSerialAndParallel) {
  for (const bool parallel : {false, true}) {
    SCOPED_TRACE(parallel ? "parallel" : "serial");
    const ContainedRun run = run_contained(
        parallel ? "contain_prepare_parallel" : "contain_prepare_serial",
        [](LoopDoubles& d) {
          d.estimator.throw_in_prepare = 1;
          d.controller.throw_in_prepare = 4;
        },
        parallel);
    ASSERT_EQ(run.report.outcome, rt::RunOutcome::completed) << run.report.message;
    EXPECT_EQ(run.report.estimator_prepare_failures, 1u);
    EXPECT_EQ(run.report.controller_prepare_failures, 1u);
    EXPECT_EQ(event_rows(run),
              (std::vector<std::string>{
                  "0.2|estimator|prepare|failed|\"estimator (test_est): prepare threw: injected "
                  "throw in prepare\"",
                  "0.8|controller|prepare|failed|\"controller (test_ctl): prepare threw an "
                  "unknown exception\""}));
  }
}

TEST(PluginContainment, AThrowingReadIsAFailedReadAndTheRunGoesOn) {
  const ContainedRun run =
      run_contained("contain_read", [](LoopDoubles& d) { d.hardware.throw_on_read = 5; });
  ASSERT_EQ(run.report.outcome, rt::RunOutcome::completed) << run.report.message;
  EXPECT_EQ(run.report.faults, 1u);
  EXPECT_EQ(run.report.fallbacks, 1u);
  EXPECT_EQ(event_rows(run),
            (std::vector<std::string>{"0.8|hardware|read|failed|\"hardware (test_udp): read "
                                      "threw: injected throw in read\""}));
}

TEST(PluginContainment, AThrowingWriteIsAFailedWrite) {
  const ContainedRun run =
      run_contained("contain_write", [](LoopDoubles& d) { d.hardware.throw_on_write = 2; });
  ASSERT_EQ(run.report.outcome, rt::RunOutcome::completed) << run.report.message;
  EXPECT_EQ(run.report.faults, 1u);
  EXPECT_EQ(event_rows(run),
            (std::vector<std::string>{"0.2|hardware|write|failed|\"hardware (test_udp): write "
                                      "threw: injected throw in write\""}));
  EXPECT_EQ(run.log[2][column_of(run.log, "hw_result")], "2");
}

TEST(PluginContainment, AThrowInDiagnosticsLeavesThatRowsValuesEmpty) {
  const ContainedRun run = run_contained(
      "contain_diagnostics", [](LoopDoubles& d) { d.controller.throw_in_diagnostics = 5; });
  ASSERT_EQ(run.report.outcome, rt::RunOutcome::completed) << run.report.message;
  EXPECT_EQ(event_rows(run),
            (std::vector<std::string>{"1|controller|diagnostics|failed|\"controller (test_ctl): "
                                      "diagnostics threw: injected throw in diagnostics\""}));
  EXPECT_EQ(run.report.fallbacks, 0u);  // Diagnostics do not touch the command.
}

TEST(PluginContainment, EventsAreCountedByKindWithTheirTimes) {
  const ContainedRun run = run_contained("contain_counts", [](LoopDoubles& d) {
    d.controller.fault_from_tick = 2;
    d.controller.fault_until_tick = 5;
    d.controller.fault_status = rt::TickStatus::degraded("iteration limit");
    d.estimator.throw_in_feedback = 7;
  });
  const rt::EventSummary& events = run.report.events;
  EXPECT_EQ(events.count, 4u);
  EXPECT_EQ(events.degraded, 3u);
  EXPECT_EQ(events.failed, 1u);
  ASSERT_EQ(events.kinds.size(), 2u);
  EXPECT_EQ(events.kinds[0].plugin_text(), "controller");
  EXPECT_EQ(events.kinds[0].phase_text(), "feedback");
  EXPECT_EQ(events.kinds[0].message_text(), "iteration limit");
  EXPECT_EQ(events.kinds[0].count, 3u);
  EXPECT_DOUBLE_EQ(events.kinds[0].first_time_s, 0.4);
  EXPECT_DOUBLE_EQ(events.kinds[0].last_time_s, 0.8);
  EXPECT_EQ(events.kinds[1].message_text(),
            "estimator (test_est): feedback threw: injected throw in feedback");
  // Degraded commands are still used.
  EXPECT_EQ(run.report.fallbacks, 1u);
}

}  // namespace
}  // namespace furrow::testing
