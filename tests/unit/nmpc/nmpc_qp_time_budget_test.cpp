// qp.max_time_us: a tick whose QP runs out of its budget stops it (status max_time_reached,
// counted in the qp_timeouts diagnostic) and either applies the usable iterate as a degraded
// tick or fails the tick, leaving the command untouched.

#include <gtest/gtest.h>

#include "closed_loop.hpp"

namespace furrow::nmpc {
namespace {

using runtime::defaults;
using testing::CircleReference;
using testing::context_for;

/// Runs `ticks` ticks on the circle; returns the controller's timeout count.
long timeouts_after(double max_time_us, int ticks, int& degraded, int& failed) {
  const CircleReference circle(8.0, 1.0);
  runtime::ParameterSet parameters = defaults(NmpcController::schema());
  parameters.set(keys::kQpMaxTime, max_time_us);
  NmpcController controller;
  EXPECT_TRUE(controller.configure(parameters, context_for(circle)));
  runtime::Estimate estimate;
  estimate.parameters = model::full_traction(0.0);
  runtime::Command previous;
  previous.input << std::atan(1.4 / 8.0), 0.0, 62.5;
  for (int tick = 0; tick < ticks; ++tick) {
    const double time_s = 0.2 * tick;
    estimate.state = circle.at(time_s).state;
    runtime::Command command = previous;
    const runtime::TickStatus status =
        controller.feedback({time_s, &estimate, &circle, &previous}, command);
    if (status.code == runtime::TickCode::degraded) {
      ++degraded;
      EXPECT_EQ(status.message, "nmpc: the QP hit its time budget (qp.max_time_us)");
    } else if (status.code == runtime::TickCode::failed) {
      ++failed;
      EXPECT_EQ(command.input, previous.input);
    }
    std::array<double, 6> values{};
    controller.diagnostics(values);
    if (max_time_us > 0.0) EXPECT_EQ(values[2], 6.0);  // QpStatus::max_time_reached
    controller.prepare(time_s + 0.2);
    previous = command;
  }
  std::array<double, 6> values{};
  controller.diagnostics(values);
  EXPECT_EQ(values[5], static_cast<double>(controller.qp_timeouts()));
  return controller.qp_timeouts();
}

TEST(NmpcQpTimeBudget, EveryQpStoppedByTheBudgetIsCountedAndNeverSendsAnUnusableCommand) {
  int degraded = 0, failed = 0;
  // 1 ns: no QP gets a second iteration.
  EXPECT_EQ(timeouts_after(1e-3, 6, degraded, failed), 6);
  EXPECT_EQ(degraded + failed, 6);
}

// Negative control: without a budget no tick is stopped, none degraded or failed.
TEST(NmpcQpTimeBudget, WithoutABudgetNothingIsStopped) {
  int degraded = 0, failed = 0;
  EXPECT_EQ(timeouts_after(0.0, 6, degraded, failed), 0);
  EXPECT_EQ(degraded, 0);
  EXPECT_EQ(failed, 0);
}

}  // namespace
}  // namespace furrow::nmpc
