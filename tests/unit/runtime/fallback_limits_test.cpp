// The loop's limits on running without a usable command: a controller that returns NaN with
// an ok status on every tick no longer drives to the end on the fallback and exits
// "completed": after run.max_consecutive_failures ticks the run stops with a safe stop and a
// fault; a run that completes with more than run.max_fallback_share of its ticks on the
// fallback is flagged too_many_fallbacks. A run with a short failure completes (the negative
// control).

#include <gtest/gtest.h>

#include "loop_test_doubles.hpp"

namespace furrow::testing {
namespace {

struct LimitRun {
  LoopDoubles doubles{10.0};
  rt::RunReport report;
};

/// 51 ticks of 0.2 s (t = 0 .. 10 s); controller feedbacks from .. until - 1 return NaN, ok.
void run_with_nan(LimitRun& run, int from, int until, const std::string& name) {
  run.doubles.controller.fault_from_tick = from;
  run.doubles.controller.fault_until_tick = until;
  run.doubles.controller.fault_status = rt::TickStatus::ok();
  run.doubles.controller.fault_nan = true;
  rt::RunSettings settings = quiet_settings(0.2, 10.0);
  settings.max_consecutive_failures = 10;
  settings.max_fallback_share = 0.25;
  rt::ControlLoop loop(settings, run.doubles.participants());
  const std::atomic<bool> stop{false};
  run.report = loop.run(log_path_for(name), stop);
}

TEST(FallbackLimits, ANanWithAnOkStatusOnEveryTickEndsInASafeStopAfterTheLimit) {
  LimitRun run;
  run_with_nan(run, 5, 1000, "limit_nan_forever");
  EXPECT_EQ(run.report.outcome, rt::RunOutcome::fault);
  EXPECT_EQ(run.report.message,
            "no usable command on 10 consecutive ticks (run.max_consecutive_failures; last: "
            "controller: non-finite command); safe stop sent");
  EXPECT_EQ(run.report.ticks, 15u);  // Ticks 5 .. 14 failed; the 10th ends the run.
  EXPECT_EQ(run.report.fallbacks, 10u);
  const auto& written = run.doubles.hardware.written;
  ASSERT_EQ(written.size(), 16u);
  EXPECT_EQ(written.back().mode, rt::CommandMode::safe_stop);
  for (const rt::Command& command : written) EXPECT_TRUE(command.input.allFinite());
}

TEST(FallbackLimits, ARunCompletedMostlyOnTheFallbackIsFlagged) {
  LimitRun run;
  // Nine failed ticks in every ten: never ten in a row, 46 % of the run.
  rt::RunSettings settings = quiet_settings(0.2, 10.0);
  struct Intermittent final : rt::Controller {
    rt::Status configure(const rt::ParameterSet&, const rt::PluginContext&) override {
      return rt::Status::ok();
    }
    rt::TickStatus feedback(const rt::ControlRequest&, rt::Command& command) noexcept override {
      const int tick = calls++;
      command.input.setZero();
      command.input(model::input::hp) = 30.0;
      return tick % 2 == 1 ? rt::TickStatus::failed("solver diverged") : rt::TickStatus::ok();
    }
    int calls = 0;
  } intermittent;
  rt::LoopParticipants parts = run.doubles.participants();
  parts.controller = &intermittent;
  rt::ControlLoop loop(settings, parts);
  const std::atomic<bool> stop{false};
  run.report = loop.run(log_path_for("limit_share"), stop);
  EXPECT_EQ(run.report.outcome, rt::RunOutcome::too_many_fallbacks);
  EXPECT_EQ(run.report.fallbacks, 25u);
  EXPECT_EQ(run.report.message,
            "25 of 51 ticks (49.0 %) used the fallback command, more than "
            "run.max_fallback_share = 0.25; safe stop sent");
}

TEST(FallbackLimits, AShortFailureCompletes) {
  LimitRun run;
  run_with_nan(run, 5, 14, "limit_nan_short");  // Nine ticks: one below the limit.
  EXPECT_EQ(run.report.outcome, rt::RunOutcome::completed) << run.report.message;
  EXPECT_EQ(run.report.fallbacks, 9u);
  EXPECT_EQ(run.report.ticks, 51u);
}

}  // namespace
}  // namespace furrow::testing
