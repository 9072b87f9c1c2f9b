// lagged_actuator_position: the closed-form step of a lagged, rate-limited actuator against the
// simulated vehicle's ODE a' = clamp((target - a) / T, -R, R) and hand-computed values.
#include "furrow/model/actuator_response.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace furrow::model {
namespace {

/// The ODE by RK4 at 0.1 ms.
double integrate_actuator(double a, double target, double rate_limit, double time_constant_s,
                          double period_s) {
  auto rate = [&](double p) {
    return std::clamp((target - p) / time_constant_s, -rate_limit, rate_limit);
  };
  constexpr int kSteps = 2000;
  const double h = period_s / kSteps;
  for (int i = 0; i < kSteps; ++i) {
    const double k1 = rate(a), k2 = rate(a + 0.5 * h * k1), k3 = rate(a + 0.5 * h * k2),
                 k4 = rate(a + h * k3);
    a += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return a;
}

TEST(LaggedActuatorPosition, IsTheSimulatedActuatorAfterOnePeriod) {
  // A small step (pure lag), one that ramps part of the period, one that ramps all of it, and
  // each downwards.
  for (const double target : {0.05, 0.2, 0.6, -0.05, -0.2, -0.6}) {
    SCOPED_TRACE(target);
    EXPECT_NEAR(lagged_actuator_position(0.0, target, 0.5, 0.3, 0.2),
                integrate_actuator(0.0, target, 0.5, 0.3, 0.2), 1e-7);
  }
}

TEST(LaggedActuatorPosition, MatchesTheHandComputedRampAndLag) {
  // A small step is a pure lag: 1 - exp(-0.2 / 0.3) of it after 0.2 s.
  EXPECT_NEAR(lagged_actuator_position(0.0, 0.05, 0.5, 0.3, 0.2),
              0.05 * (1.0 - std::exp(-0.2 / 0.3)), 1e-12);
  // Ramping the whole period moves exactly rate x period.
  EXPECT_DOUBLE_EQ(lagged_actuator_position(0.0, 0.6, 0.5, 0.3, 0.2), 0.1);
  // Ramp for (0.2 - 0.15) / 0.5 = 0.1 s to 0.05, then the lag for 0.1 s on the 0.15 rad gap.
  EXPECT_NEAR(lagged_actuator_position(0.0, 0.2, 0.5, 0.3, 0.2), 0.2 - 0.15 * std::exp(-0.1 / 0.3),
              1e-12);
}

TEST(LaggedActuatorPosition, WithoutALagMovesAtItsRateUpToTheTarget) {
  EXPECT_DOUBLE_EQ(lagged_actuator_position(0.0, 0.05, 0.5, 0.0, 0.2), 0.05);
  EXPECT_DOUBLE_EQ(lagged_actuator_position(0.0, 0.6, 0.5, 0.0, 0.2), 0.1);
  EXPECT_DOUBLE_EQ(lagged_actuator_position(0.3, -0.6, 0.5, 0.0, 0.2), 0.2);
}

}  // namespace
}  // namespace furrow::model
