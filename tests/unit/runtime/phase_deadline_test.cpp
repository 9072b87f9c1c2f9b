// Realtime deadlines: a feedback phase longer than deadline_fraction x period is replaced by
// the fallback (phase_deadline_action = "fallback") or only counted ("log"); a tick longer
// than the period is an overrun. The slow phases sleep far past their deadlines and the fast
// ones take microseconds, so the assertions are on counters, never on measured times.

#include <gtest/gtest.h>

#include "loop_test_doubles.hpp"

namespace furrow::testing {
namespace {

struct SlowRun {
  LoopDoubles doubles{10.0};
  rt::RunReport report;
  std::vector<std::vector<std::string>> log;
};

/// 10 ticks of 0.4 s with a 100 ms deadline (fraction 0.25); controller feedbacks 3, 4 and 5
/// sleep `sleep_s`. A 150 ms sleep leaves 250 ms of the period, so a loaded machine does not
/// turn a late feedback into an overrun.
void run_slow(SlowRun& run, rt::ClockMode mode, rt::PhaseDeadlineAction action, double sleep_s,
              const std::string& name) {
  run.doubles.controller.slow_from_tick = 3;
  run.doubles.controller.slow_until_tick = 6;
  run.doubles.controller.slow_feedback_s = sleep_s;
  rt::RunSettings settings = quiet_settings(0.4, 3.6);
  settings.mode = mode;
  settings.deadline_fraction = 0.25;
  settings.phase_deadline_action = action;
  // 3 late ticks of 10 are 30 % fallback ticks: this test is about the deadline, not the limit.
  settings.max_fallback_share = 1.0;
  rt::ControlLoop loop(settings, run.doubles.participants());
  const std::atomic<bool> stop{false};
  run.report = loop.run(log_path_for(name), stop);
  run.log = read_cells(log_path_for(name));
}

std::string cell(const SlowRun& run, std::size_t tick, const std::string& column) {
  const std::size_t index = column_of(run.log, column);
  EXPECT_NE(index, std::string::npos) << column;
  return index == std::string::npos ? std::string() : run.log[tick + 1][index];
}

TEST(PhaseDeadline, ALateFeedbackIsReplacedByTheFallbackAndCounted) {
  SlowRun run;
  // 150 ms: past the 100 ms deadline, well inside the 400 ms period.
  run_slow(run, rt::ClockMode::realtime, rt::PhaseDeadlineAction::fallback, 0.15, "late_fb");
  const rt::RunReport& report = run.report;
  ASSERT_EQ(report.outcome, rt::RunOutcome::completed) << report.message;
  ASSERT_EQ(report.ticks, 10u);
  EXPECT_EQ(report.phase_deadline_misses, 3u);
  EXPECT_EQ(report.fallbacks, 3u);
  EXPECT_EQ(report.deadline_misses, 3u);
  EXPECT_EQ(report.overruns, 0u);
  EXPECT_EQ(report.controller_failures, 0u);  // Late, not failed.

  const auto& written = run.doubles.hardware.written;
  ASSERT_EQ(written.size(), 11u);
  // Back on the primary the hydrostat rises from the hold's 0 at 50 %/s, 20 % per 0.4 s tick.
  const double expected_hp_pct[] = {50.0, 50.0, 50.0, 0.0, 0.0, 0.0, 20.0, 40.0, 50.0, 50.0};
  for (std::size_t k = 0; k < 10; ++k) {
    const bool late = k >= 3 && k <= 5;
    EXPECT_EQ(written[k].input(model::input::hp), expected_hp_pct[k]) << k;
    EXPECT_EQ(cell(run, k, "phase_deadline_miss"), late ? "1" : "0") << k;
    EXPECT_EQ(cell(run, k, "fallback"), late ? "1" : "0") << k;
    EXPECT_EQ(cell(run, k, "ctl_result"), "0") << k;
  }
  // Steering is held at the last command sent on time.
  for (std::size_t k = 3; k <= 5; ++k) {
    EXPECT_EQ(written[k].input(model::input::delta_t), written[2].input(model::input::delta_t));
  }
}

TEST(PhaseDeadline, WithTheLogActionALateFeedbackIsOnlyCounted) {
  SlowRun run;
  run_slow(run, rt::ClockMode::realtime, rt::PhaseDeadlineAction::log, 0.15, "late_log");
  const rt::RunReport& report = run.report;
  ASSERT_EQ(report.outcome, rt::RunOutcome::completed) << report.message;
  EXPECT_EQ(report.phase_deadline_misses, 3u);
  EXPECT_EQ(report.fallbacks, 0u);
  const auto& written = run.doubles.hardware.written;
  ASSERT_EQ(written.size(), 11u);
  for (std::size_t k = 0; k < 10; ++k) {
    EXPECT_EQ(written[k].input(model::input::hp), 50.0) << k;
    EXPECT_EQ(cell(run, k, "phase_deadline_miss"), k >= 3 && k <= 5 ? "1" : "0") << k;
  }
}

TEST(PhaseDeadline, FastModeNeverJudgesTheFeedbackPhase) {
  SlowRun run;
  run_slow(run, rt::ClockMode::fast, rt::PhaseDeadlineAction::fallback, 0.15, "late_fast");
  const rt::RunReport& report = run.report;
  ASSERT_EQ(report.outcome, rt::RunOutcome::completed) << report.message;
  EXPECT_EQ(report.phase_deadline_misses, 0u);
  EXPECT_EQ(report.fallbacks, 0u);
  // The tick deadline is still measured: these ticks would not fit in real time.
  EXPECT_EQ(report.deadline_misses, 3u);
}

TEST(Overrun, ATickLongerThanThePeriodIsCountedAndTheScheduleCatchesUp) {
  SlowRun run;
  // 500 ms: the whole 400 ms period and more.
  run_slow(run, rt::ClockMode::realtime, rt::PhaseDeadlineAction::log, 0.5, "overrun");
  const rt::RunReport& report = run.report;
  ASSERT_EQ(report.outcome, rt::RunOutcome::completed) << report.message;
  EXPECT_EQ(report.overruns, 3u);
  EXPECT_EQ(report.deadline_misses, 3u);
  // Late ticks start at once instead of skipping their slot: every tick still runs.
  EXPECT_EQ(report.ticks, 10u);
  for (std::size_t k = 0; k < 10; ++k) {
    EXPECT_EQ(cell(run, k, "overrun"), k >= 3 && k <= 5 ? "1" : "0") << k;
    EXPECT_EQ(cell(run, k, "deadline_miss"), k >= 3 && k <= 5 ? "1" : "0") << k;
  }
  EXPECT_EQ(report.timing.jitter_us.count(), 10u);
}

}  // namespace
}  // namespace furrow::testing
