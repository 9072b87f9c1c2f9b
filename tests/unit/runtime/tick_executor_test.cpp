// The tick executor alone: the feedback half writes the controller's command; a failed or
// non-finite controller, or an estimate that is unusable, is replaced by the fallback
// (hydrostat 0, steering held) before anything reaches the hardware; the preparation half
// prepares for t + period; the final tick writes the safe stop.

#include "tick_executor.hpp"

#include <gtest/gtest.h>

#include "loop_test_doubles.hpp"

namespace furrow::testing {
namespace {

struct Executor {
  LoopDoubles doubles{10.0};
  rt::RunSettings settings = quiet_settings(0.2, 1.0);
  rt::TickExecutor executor{
      settings,
      {&doubles.hardware, &doubles.estimator, &doubles.controller, &doubles.reference},
      nullptr};

  rt::TickRecord tick(int k) {
    rt::TickRecord record;
    record.time_s = 0.2 * k;
    executor.read(record);
    executor.feedback_half(record);
    executor.preparation_half(record);
    return record;
  }
};

TEST(TickExecutor, TheFeedbackHalfWritesTheControllersCommand) {
  Executor run;
  const rt::TickRecord tick = run.tick(0);
  EXPECT_EQ(tick.est_status.code, rt::TickCode::ok);
  EXPECT_EQ(tick.ctl_status.code, rt::TickCode::ok);
  EXPECT_FALSE(tick.fell_back);
  ASSERT_EQ(run.doubles.hardware.written.size(), 1u);
  EXPECT_EQ(run.doubles.hardware.written[0].input(model::input::hp), 50.0);
  EXPECT_EQ(run.executor.command().input(model::input::hp), 50.0);
  EXPECT_TRUE(std::isfinite(tick.compute_us));
}

TEST(TickExecutor, AFailedControllerIsReplacedByTheFallbackWithSteeringHeld) {
  Executor run;
  run.doubles.controller.fault_from_tick = 1;
  run.doubles.controller.fault_until_tick = 2;
  (void)run.tick(0);
  const rt::TickRecord failed = run.tick(1);
  EXPECT_EQ(failed.ctl_status.code, rt::TickCode::failed);
  EXPECT_EQ(failed.ctl_status.message, "solver diverged");
  EXPECT_TRUE(failed.fell_back);
  const auto& written = run.doubles.hardware.written;
  ASSERT_EQ(written.size(), 2u);
  EXPECT_EQ(written[1].input(model::input::hp), 0.0);
  EXPECT_EQ(written[1].input(model::input::delta_t), written[0].input(model::input::delta_t));
}

TEST(TickExecutor, ANonFiniteCommandWithAnOkStatusIsAFailure) {
  Executor run;
  run.doubles.controller.fault_from_tick = 0;
  run.doubles.controller.fault_until_tick = 1;
  run.doubles.controller.fault_status = rt::TickStatus::ok();
  run.doubles.controller.fault_nan = true;
  const rt::TickRecord tick = run.tick(0);
  EXPECT_EQ(tick.ctl_status.code, rt::TickCode::failed);
  EXPECT_EQ(tick.ctl_status.message, "non-finite command");
  EXPECT_TRUE(tick.fell_back);
  EXPECT_TRUE(run.doubles.hardware.written[0].input.allFinite());
}

TEST(TickExecutor, WithoutAMeasurementNeitherEstimatorNorControllerRuns) {
  Executor run;
  run.doubles.hardware.fresh_until_s = 0.0;
  run.doubles.hardware.stale_status = rt::TickStatus::failed("no fresh packet");
  const rt::TickRecord tick = run.tick(0);
  EXPECT_EQ(tick.est_status.message, "not run: no measurement");
  EXPECT_EQ(tick.ctl_status.message, "not run: no estimate");
  EXPECT_EQ(run.doubles.estimator.feedbacks, 0);
  EXPECT_EQ(run.doubles.controller.feedbacks, 0);
  EXPECT_TRUE(tick.fell_back);
}

TEST(TickExecutor, ThePreparationHalfPreparesForTheNextTick) {
  Executor run;
  (void)run.tick(0);
  (void)run.tick(1);
  EXPECT_EQ(run.doubles.controller.next_times, (std::vector<double>{0.2, 0.4}));
}

TEST(TickExecutor, TheFinalTickWritesTheSafeStopWithoutControl) {
  Executor run;
  (void)run.tick(0);
  rt::TickRecord final_tick;
  final_tick.time_s = 0.2;
  run.executor.read(final_tick);
  run.executor.safe_stop_tick(final_tick);
  EXPECT_FALSE(final_tick.control_ran);
  EXPECT_EQ(run.doubles.controller.feedbacks, 1);
  ASSERT_EQ(run.doubles.hardware.written.size(), 2u);
  EXPECT_EQ(run.doubles.hardware.written[1].mode, rt::CommandMode::safe_stop);
  EXPECT_EQ(run.doubles.hardware.written[1].input(model::input::hp), 0.0);
}

}  // namespace
}  // namespace furrow::testing
