// qp.max_time_us: a tick whose QP runs out of its budget stops it once its iterate is usable
// (status max_time_reached, counted in the qp_timeouts diagnostic) and applies that iterate as a
// degraded tick. Even a budget of 1 ns fails no tick: the QP goes on until its iterate meets its
// dynamics and bounds (with 60-150 us the figure-8 used to end in a safe stop).

#include <gtest/gtest.h>

#include "closed_loop.hpp"

namespace furrow::nmpc {
namespace {

using runtime::defaults;
using testing::CircleReference;
using testing::context_for;

/// Runs `ticks` ticks on the circle; returns the controller's timeout count. `stopped` counts the
/// ticks whose last QP status was max_time_reached.
long timeouts_after(double max_time_us, int ticks, int& degraded, int& failed, int& stopped) {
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
    if (values[2] == 6.0) ++stopped;  // QpStatus::max_time_reached
    controller.prepare(time_s + 0.2);
    previous = command;
  }
  std::array<double, 6> values{};
  controller.diagnostics(values);
  EXPECT_EQ(values[5], static_cast<double>(controller.qp_timeouts()));
  return controller.qp_timeouts();
}

TEST(NmpcQpTimeBudget, EveryQpStoppedByTheBudgetIsCountedAndNoTickFails) {
  int degraded = 0, failed = 0, stopped = 0;
  // 1 ns: every QP stops at its first usable iterate, unless that one has converged.
  const long timeouts = timeouts_after(1e-3, 6, degraded, failed, stopped);
  EXPECT_GT(timeouts, 0);
  EXPECT_EQ(timeouts, stopped);
  EXPECT_EQ(degraded, stopped);
  EXPECT_EQ(failed, 0);
}

// Negative control: without a budget no tick is stopped, none degraded or failed.
TEST(NmpcQpTimeBudget, WithoutABudgetNothingIsStopped) {
  int degraded = 0, failed = 0, stopped = 0;
  EXPECT_EQ(timeouts_after(0.0, 6, degraded, failed, stopped), 0);
  EXPECT_EQ(stopped, 0);
  EXPECT_EQ(degraded, 0);
  EXPECT_EQ(failed, 0);
}

}  // namespace
}  // namespace furrow::nmpc
