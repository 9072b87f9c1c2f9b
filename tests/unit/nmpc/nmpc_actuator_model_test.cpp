// The nmpc controller's model of its actuators and of the trailer: each stage's command change
// is bounded by rate limit x interval (and the sent command never changes faster), each
// prediction starts from the measured or observed actuator positions, the observer follows the
// sim's lag and rate limit, and the trailer's steering moves the predicted trailer at eta = 1.

#include <gtest/gtest.h>

#include <cmath>

#include "closed_loop.hpp"
#include "furrow/nmpc/actuator_observer.hpp"

namespace furrow::nmpc {
namespace {

using runtime::defaults;
using testing::CircleReference;
using testing::context_for;
using testing::StraightReference;

NmpcSettings settings_of(const runtime::ParameterSet& parameters) {
  NmpcSettings settings;
  EXPECT_TRUE(read_settings(parameters, 0.2, settings));
  return settings;
}

TEST(NmpcActuatorModel, EveryStagesCommandChangeIsBoundedByRateTimesInterval) {
  runtime::ParameterSet parameters = defaults(NmpcController::schema());
  parameters.set(keys::kTractorSteerRate, 0.8);
  NmpcProblem problem(settings_of(parameters), model::VehicleConstants{});
  ASSERT_EQ(problem.horizon(), 15);
  for (int k = 0; k < problem.horizon(); ++k) {
    // 0.8 rad/s and the default 0.5 rad/s and 50 %/s over 0.2 s intervals.
    EXPECT_DOUBLE_EQ(problem.ocp().u_upper[k](0), 0.16);
    EXPECT_DOUBLE_EQ(problem.ocp().u_upper[k](1), 0.1);
    EXPECT_DOUBLE_EQ(problem.ocp().u_upper[k](2), 10.0);
    EXPECT_EQ(problem.ocp().u_lower[k], -problem.ocp().u_upper[k]);
  }
}

/// Largest change of each command between two ticks over a start 1 m beside a circle with a
/// 0.5 rad heading error (the disturbance that locked the old loop into its weave).
model::InputVector largest_command_change(const runtime::ParameterSet& parameters) {
  const CircleReference circle(6.0, 1.0);
  testing::ClosedLoop loop(circle, parameters, model::full_traction(0.0),
                           model::full_traction(0.0));
  loop.state = circle.at(0.0).state;
  loop.state(model::state::yt) += 1.0;
  loop.state(model::state::psit) += 0.5;
  loop.state(model::state::v) = 1.0;
  loop.command.input << 0.0, 0.0, 62.5;
  const auto records = loop.run(150);
  model::InputVector largest = model::InputVector::Zero();
  for (std::size_t i = 1; i < records.size(); ++i) {
    largest = largest.cwiseMax((records[i].input - records[i - 1].input).cwiseAbs());
  }
  return largest;
}

TEST(NmpcActuatorModel, TheCommandNeverChangesFasterThanTheRateLimits) {
  const model::InputVector largest = largest_command_change(defaults(NmpcController::schema()));
  EXPECT_LE(largest(0), 0.5 * 0.2 + 1e-9);
  EXPECT_LE(largest(1), 0.5 * 0.2 + 1e-9);
  EXPECT_LE(largest(2), 50.0 * 0.2 + 1e-7);
  EXPECT_GT(largest(0), 0.09);  // the bound is reached: the test sees a rate-limited command
}

TEST(NmpcActuatorModel, NegativeControlWithoutTheRateLimitTheSteeringJumps) {
  runtime::ParameterSet parameters = defaults(NmpcController::schema());
  parameters.set(keys::kTractorSteerRate, 50.0);
  EXPECT_GT(largest_command_change(parameters)(0), 0.15);
}

/// The first node of the prediction after one feedback with the tractor steering measured at
/// 0.3 rad and the trailer steering at -0.1 rad while the last command was 0.
AugmentedState first_node_with_measured_steering(const std::string& start) {
  const StraightReference line(1.0);
  runtime::ParameterSet parameters = defaults(NmpcController::schema());
  parameters.set(keys::kActuatorStart, start);
  NmpcController controller;
  EXPECT_TRUE(controller.configure(parameters, context_for(line)));
  runtime::Estimate estimate;
  estimate.state = line.at(0.0).state;
  estimate.parameters = model::full_traction(0.0);
  runtime::Command previous;
  previous.input << 0.0, 0.0, 62.5;
  runtime::Measurement measurement;
  measurement.valid.fill(true);
  measurement.values(model::output::delta_t) = 0.3;
  measurement.values(model::output::delta_i) = -0.1;
  measurement.values(model::output::hp) = 40.0;
  runtime::Command command = previous;
  runtime::ControlRequest request{0.0, &estimate, &line, &previous, &measurement};
  EXPECT_TRUE(controller.feedback(request, command).usable());
  return controller.prediction().x[0];
}

TEST(NmpcActuatorModel, ThePredictionStartsFromTheMeasuredActuatorPositions) {
  const AugmentedState z0 = first_node_with_measured_steering("observer");
  EXPECT_DOUBLE_EQ(z0(kActuatorOffset + 0), 0.3);
  EXPECT_DOUBLE_EQ(z0(kActuatorOffset + 1), -0.1);
  EXPECT_DOUBLE_EQ(z0(kActuatorOffset + 2), 40.0);
  // The rates are counted from the last command, which the actuators are still chasing.
  EXPECT_DOUBLE_EQ(z0(kCommandOffset + 0), 0.0);
  EXPECT_DOUBLE_EQ(z0(kCommandOffset + 2), 62.5);
  // Negative control: actuators.start = "command" starts from the last command instead.
  const AugmentedState from_command = first_node_with_measured_steering("command");
  EXPECT_DOUBLE_EQ(from_command(kActuatorOffset + 0), 0.0);
}

TEST(NmpcActuatorModel, TheObserverFollowsTheLagAndTheRateLimitOfTheSimulatedActuator) {
  NmpcSettings settings;
  settings.actuator_measurement_gain = 0.25;
  ActuatorObserver observer(settings, 0.2);
  runtime::Measurement measurement;
  measurement.valid.fill(true);
  measurement.values(model::output::delta_t) = 0.1;
  const model::InputVector zero = model::InputVector::Zero();
  EXPECT_DOUBLE_EQ(observer.update(&measurement, zero)(0), 0.1);  // first: the measurement
  measurement.values(model::output::delta_t) = 0.2;
  // Predicted 0.1 exp(-2/3) under a zero command, then a quarter of the surprise.
  const double predicted = 0.1 * std::exp(-0.2 / 0.3);
  EXPECT_NEAR(observer.update(&measurement, zero)(0), predicted + 0.25 * (0.2 - predicted), 1e-12);
}

/// d y^i_{k+1} / d du^i on one interval at eta = 1, from straight driving at 1 m/s with the
/// trailer steering and hitch at rest.
double trailer_lateral_sensitivity(const std::string& articulation) {
  runtime::ParameterSet parameters = defaults(NmpcController::schema());
  parameters.set(keys::kArticulation, articulation);
  NmpcProblem problem(settings_of(parameters), model::VehicleConstants{});
  model::StateVector x;
  x << 0.0, 0.0, 0.0, -0.2, 0.0, 0.0, 1.0;
  const AugmentedState z =
      problem.initial_state(x, model::full_traction(0.0), model::InputVector(0.0, 0.0, 62.5),
                            model::InputVector(0.0, 0.0, 62.5));
  ocp::DiscreteDynamics& dynamics = problem.ocp().dynamics();
  Eigen::VectorXd next(kAugmentedStateSize);
  Eigen::MatrixXd A(kAugmentedStateSize, kAugmentedStateSize), B(kAugmentedStateSize, 3), P;
  dynamics.linearize(z, Eigen::Vector3d::Zero(), model::full_traction(0.0), next, A, B, P);
  return B(model::state::yi, model::input::delta_i);
}

TEST(NmpcTrailerModel, TheTrailerSteeringMovesThePredictedTrailerAtFullTraction) {
  // link_yaw (default): a trailer steering command turns the wheel's heading through the lag,
  // and the wheel moves sideways within the interval (dy^i / d delta^i < 0: steering left
  // turns the wheel right of the link).
  const double link_yaw = trailer_lateral_sensitivity("link_yaw");
  EXPECT_LT(link_yaw, -1e-3);
  // Negative control: with beta = psi^t - psi^i - delta^i eq. (1)'s trailer term is
  // psi^t - psi^i - (1 - eta) delta^i, which at eta = 1 has no delta^i in it.
  EXPECT_NEAR(trailer_lateral_sensitivity("state"), 0.0, 1e-12);
}

}  // namespace
}  // namespace furrow::nmpc
