// The controller chain in the tick executor: the first link with a usable command (ok status,
// finite, within the actuator ranges) computes the tick's command, the hold command comes after
// the last; every fallback gets each tick's request (estimate, measurement, the command the
// vehicle got) and runs its preparation every tick, serial and on the worker; a change of
// source is described with the reason the links before were refused.

#include <gtest/gtest.h>

#include <limits>
#include <memory>
#include <vector>

#include "loop_test_doubles.hpp"
#include "preparation_worker.hpp"
#include "tick_executor.hpp"

namespace furrow::testing {
namespace {

/// A constant command; fails, or returns NaN or an out-of-range steering, on chosen ticks.
/// Records what each call received.
class ConstantController final : public rt::Controller {
 public:
  explicit ConstantController(double steering_rad, double hp_pct = 30.0) {
    input_ << steering_rad, 0.0, hp_pct;
    previous_steering.reserve(64);
  }
  rt::Status configure(const rt::ParameterSet&, const rt::PluginContext&) override {
    return rt::Status::ok();
  }
  rt::TickStatus feedback(const rt::ControlRequest& request, rt::Command& command) override {
    const int tick = feedbacks++;
    if (previous_steering.size() < previous_steering.capacity()) {
      previous_steering.push_back(request.previous_command->input(model::input::delta_t));
    }
    command.input = input_;
    command.mode = rt::CommandMode::run;
    if (tick < fault_from_tick || tick >= fault_until_tick) return rt::TickStatus::ok();
    if (fault == Fault::fail) return rt::TickStatus::failed("diverged");
    command.input(model::input::delta_t) =
        fault == Fault::nan ? std::numeric_limits<double>::quiet_NaN() : 3.0;
    return rt::TickStatus::ok();
  }
  rt::TickStatus prepare(double next_time_s) override {
    ++prepares;
    last_next_time_s = next_time_s;
    return rt::TickStatus::ok();
  }

  enum class Fault { fail, nan, out_of_range };
  Fault fault = Fault::fail;
  int fault_from_tick = -1, fault_until_tick = -1;
  int feedbacks = 0, prepares = 0;
  double last_next_time_s = -1.0;
  std::vector<double> previous_steering;

 private:
  model::InputVector input_;
};

struct Chain {
  explicit Chain(bool parallel = false) {
    if (parallel) worker = std::make_unique<rt::PreparationWorker>();
    executor = std::make_unique<rt::TickExecutor>(
        settings,
        rt::TickPlugins{
            &doubles.hardware,
            &doubles.estimator,
            &primary,
            &doubles.reference,
            "hardware",
            "estimator",
            "controller (test_ctl)",
            {{&first, "controller.fallback", "controller.fallback (first)"},
             {&second, "controller.fallback.fallback", "controller.fallback.fallback (second)"}}},
        worker.get());
  }

  rt::TickRecord tick(int k) {
    rt::TickRecord record;
    record.time_s = 0.2 * k;
    executor->read(record);
    executor->feedback_half(record);
    executor->preparation_half(record);
    return record;
  }
  double written_steering(std::size_t k) const {
    return doubles.hardware.written.at(k).input(model::input::delta_t);
  }

  LoopDoubles doubles{10.0};
  rt::RunSettings settings = quiet_settings(0.2, 1.0);
  ConstantController primary{0.05, 50.0}, first{0.02, 40.0}, second{-0.02, 20.0};
  std::unique_ptr<rt::PreparationWorker> worker;
  std::unique_ptr<rt::TickExecutor> executor;
};

TEST(ControllerChain, ThePrimaryComputesTheCommandWhileItIsUsable) {
  Chain chain;
  const rt::TickRecord tick = chain.tick(0);
  EXPECT_EQ(tick.command_source, 0);
  EXPECT_FALSE(tick.fell_back);
  EXPECT_EQ(chain.written_steering(0), 0.05);
  EXPECT_EQ(tick.controller_switch.code, rt::TickCode::ok);
}

TEST(ControllerChain, TheFirstUsableLinkAfterTheRefusedOnesComputesTheCommand) {
  Chain chain;
  chain.primary.fault_from_tick = chain.first.fault_from_tick = 1;
  chain.primary.fault_until_tick = chain.first.fault_until_tick = 2;
  chain.first.fault = ConstantController::Fault::nan;
  (void)chain.tick(0);
  const rt::TickRecord tick = chain.tick(1);
  EXPECT_EQ(tick.command_source, 2);
  EXPECT_TRUE(tick.fell_back);
  EXPECT_FALSE(tick.held);
  EXPECT_EQ(chain.doubles.hardware.written.at(1).input(model::input::hp), 20.0);
  EXPECT_EQ(chain.written_steering(1), -0.02);  // Within one 0.1 rad step of 0.05.
  EXPECT_EQ(tick.controller_switch.code, rt::TickCode::degraded);
  EXPECT_EQ(tick.controller_switch.message,
            "to controller.fallback.fallback (second): controller (test_ctl): diverged; "
            "controller.fallback (first): non-finite command");
  EXPECT_EQ(tick.ctl_status.message, "diverged");
  const rt::TickRecord back = chain.tick(2);
  EXPECT_EQ(back.command_source, 0);
  EXPECT_EQ(back.controller_switch.message, "back to controller (test_ctl)");
}

TEST(ControllerChain, AnOutOfRangeCommandIsRefusedLikeANonFiniteOne) {
  Chain chain;
  chain.primary.fault = ConstantController::Fault::out_of_range;
  chain.primary.fault_from_tick = 0;
  chain.primary.fault_until_tick = 1;
  const rt::TickRecord tick = chain.tick(0);
  EXPECT_EQ(tick.command_source, 1);
  EXPECT_EQ(tick.ctl_status.code, rt::TickCode::failed);
  EXPECT_EQ(tick.ctl_status.message,
            "command out of range: delta_t = 3 outside [-0.6109, 0.6109] rad");
  EXPECT_EQ(chain.written_steering(0), 0.02);
}

TEST(ControllerChain, WhenEveryLinkIsRefusedTheHoldCommandIsWritten) {
  Chain chain;
  for (ConstantController* link : {&chain.primary, &chain.first, &chain.second}) {
    link->fault_from_tick = 1;
    link->fault_until_tick = 2;
  }
  (void)chain.tick(0);
  const rt::TickRecord tick = chain.tick(1);
  EXPECT_EQ(tick.command_source, -1);
  EXPECT_TRUE(tick.held);
  EXPECT_EQ(chain.doubles.hardware.written.at(1).input(model::input::hp), 0.0);
  EXPECT_EQ(chain.written_steering(1), 0.05);
  EXPECT_EQ(tick.controller_switch.message,
            "to the hold command: controller (test_ctl): diverged; controller.fallback (first): "
            "diverged; controller.fallback.fallback (second): diverged");
}

TEST(ControllerChain, EveryFallbackIsFedAndPreparedOnEveryTickSerialAndParallel) {
  for (const bool parallel : {false, true}) {
    SCOPED_TRACE(parallel ? "parallel" : "serial");
    Chain chain(parallel);
    for (int k = 0; k < 5; ++k) (void)chain.tick(k);
    for (const ConstantController* link : {&chain.primary, &chain.first, &chain.second}) {
      EXPECT_EQ(link->feedbacks, 5);
      EXPECT_EQ(link->prepares, 5);
      EXPECT_DOUBLE_EQ(link->last_next_time_s, 1.0);
    }
    // Each fallback saw the command the vehicle got (the primary's), not its own.
    EXPECT_EQ(chain.second.previous_steering, (std::vector<double>{0.0, 0.05, 0.05, 0.05, 0.05}));
  }
}

TEST(ControllerChain, AnUnusableEstimateLeavesTheFallbacksPreparingButUnfed) {
  Chain chain;
  chain.doubles.estimator.throw_in_feedback = 1;
  (void)chain.tick(0);
  const rt::TickRecord tick = chain.tick(1);
  EXPECT_TRUE(tick.held);
  EXPECT_EQ(chain.first.feedbacks, 1);
  EXPECT_EQ(chain.first.prepares, 2);
}

}  // namespace
}  // namespace furrow::testing
