// LaggedActuator: first-order lag, rate limit and saturation of one actuator.
#include "furrow/sim/lagged_actuator.hpp"

#include <gtest/gtest.h>

namespace furrow::sim {
namespace {

constexpr ActuatorLimits kSteering{0.3, 0.5, -0.6, 0.6};

TEST(LaggedActuator, MovesAtErrorOverTimeConstantBelowTheRateLimit) {
  const LaggedActuator actuator(kSteering);
  // 0.1 rad away with T = 0.3 s: 1/3 rad/s, under the 0.5 rad/s limit.
  EXPECT_DOUBLE_EQ(actuator.rate(0.0, 0.1), 0.1 / 0.3);
  EXPECT_DOUBLE_EQ(actuator.rate(0.2, 0.1), -0.1 / 0.3);
  EXPECT_EQ(actuator.rate(0.25, 0.25), 0.0);
}

TEST(LaggedActuator, NeverMovesFasterThanTheRateLimit) {
  const LaggedActuator actuator(kSteering);
  EXPECT_EQ(actuator.rate(0.0, 0.5), 0.5);
  EXPECT_EQ(actuator.rate(0.5, -0.5), -0.5);
}

TEST(LaggedActuator, SaturatesTargetsAtItsLimits) {
  const LaggedActuator actuator(kSteering);
  EXPECT_EQ(actuator.saturate(1.0), 0.6);
  EXPECT_EQ(actuator.saturate(-2.0), -0.6);
  EXPECT_EQ(actuator.saturate(0.3), 0.3);
}

}  // namespace
}  // namespace furrow::sim
