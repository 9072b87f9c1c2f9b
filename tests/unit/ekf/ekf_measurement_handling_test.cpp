// How the filter treats what it is given: the first fix, missing channels, the prediction
// input, continuous yaw angles, and a non-finite result.

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>
#include <numbers>

#include "furrow/ekf/ekf.hpp"
#include "synthetic_vehicle.hpp"

namespace furrow::ekf {
namespace {

namespace out = model::output;
namespace st = model::state;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

runtime::Measurement noise_free_fix(double trailer_yaw_rad, double beta_rad,
                                    double trailer_steer_rad) {
  const model::VehicleConstants vehicle;
  const double length_m = vehicle.hitch_offset_m + vehicle.trailer_length_m;
  runtime::Measurement measurement;
  measurement.time_s = 3.0;
  measurement.values(out::xi) = 10.0;
  measurement.values(out::yi) = -4.0;
  measurement.values(out::xt) = 10.0 + length_m * std::cos(trailer_yaw_rad);
  measurement.values(out::yt) = -4.0 + length_m * std::sin(trailer_yaw_rad);
  measurement.values(out::v) = 0.7;
  measurement.values(out::delta_i) = trailer_steer_rad;
  measurement.values(out::beta) = beta_rad;
  measurement.valid.fill(true);
  return measurement;
}

TEST(EkfMeasurements, WaitsForTheFirstGnssFixAndLeavesTheEstimateUntouched) {
  Ekf filter(EkfOptions{}, model::VehicleConstants{});
  runtime::Measurement measurement = noise_free_fix(0.0, 0.0, 0.0);
  measurement.valid[out::yi] = false;
  runtime::Estimate estimate;
  estimate.time_s = -1.0;
  const runtime::TickStatus status = filter.feedback(measurement, runtime::Command{}, estimate);
  EXPECT_EQ(status.code, runtime::TickCode::failed);
  EXPECT_EQ(status.message, "waiting for first GNSS fix");
  EXPECT_FALSE(filter.initialised());
  EXPECT_EQ(estimate.time_s, -1.0);
}

TEST(EkfMeasurements, InitialisesHeadingFromTheAntennaVectorOfAnAlignedVehicle) {
  Ekf filter(EkfOptions{}, model::VehicleConstants{});
  runtime::Estimate estimate;
  const double yaw_rad = 2.5;
  ASSERT_EQ(filter.feedback(noise_free_fix(yaw_rad, 0.0, 0.0), runtime::Command{}, estimate).code,
            runtime::TickCode::ok);
  // Exact up to atan2's rounding.
  EXPECT_NEAR(estimate.state(st::psii), yaw_rad, 1e-12);
  EXPECT_NEAR(estimate.state(st::psit), yaw_rad, 1e-12);
  EXPECT_DOUBLE_EQ(estimate.state(st::xi), 10.0);
  EXPECT_DOUBLE_EQ(estimate.state(st::v), 0.7);
  EXPECT_DOUBLE_EQ(estimate.time_s, 3.0);
  // Large initial heading variance (0.5 rad), GNSS-level position variance (0.05 m).
  EXPECT_DOUBLE_EQ(filter.covariance()(st::psit, st::psit), 0.25);
  EXPECT_DOUBLE_EQ(filter.covariance()(st::xt, st::xt), 0.0025);
}

TEST(EkfMeasurements, InitialTractorYawAddsTheMeasuredArticulationToTheTrailerYaw) {
  Ekf filter(EkfOptions{.traction = TractionMode::fixed}, model::VehicleConstants{});
  runtime::Estimate estimate;
  // beta + delta^i = psi^t - psi^i.
  ASSERT_TRUE(
      filter.feedback(noise_free_fix(-1.0, 0.1, 0.15), runtime::Command{}, estimate).usable());
  EXPECT_NEAR(estimate.state(st::psit) - estimate.state(st::psii), 0.25, 1e-12);
  EXPECT_EQ(estimate.parameters, model::full_traction(0.1));
  EXPECT_FALSE(estimate.traction_estimated);

  // Estimated traction starts at initial.traction with its standard deviation.
  Ekf estimating(EkfOptions{.initial_traction = 0.9}, model::VehicleConstants{});
  ASSERT_TRUE(
      estimating.feedback(noise_free_fix(-1.0, 0.1, 0.15), runtime::Command{}, estimate).usable());
  EXPECT_EQ(estimate.parameters, (model::ParameterVector(0.9, 0.9, 0.9, 0.1)));
  EXPECT_TRUE(estimate.traction_estimated);
  EXPECT_DOUBLE_EQ(estimating.augmented_covariance()(augmented::kappa, augmented::kappa), 0.01);
}

TEST(EkfMeasurements, SkipsAMissingSpeedMeasurementAndKeepsTrackingSpeedFromPositions) {
  testing::SyntheticVehicle vehicle(testing::SyntheticVehicleOptions{.seed = 31});
  Ekf filter(EkfOptions{}, model::VehicleConstants{});
  runtime::Estimate estimate;
  (void)filter.feedback(vehicle.measurement(), vehicle.previous_command(), estimate);
  for (int step = 1; step <= 150; ++step) {
    vehicle.advance();
    runtime::Measurement measurement = vehicle.measurement();
    if (step > 50) {
      measurement.valid[out::v] = false;
      measurement.values(out::v) = kNaN;  // Must never be read.
    }
    const runtime::TickStatus status =
        filter.feedback(measurement, vehicle.previous_command(), estimate);
    if (step > 50) {
      ASSERT_TRUE(status.usable());
      EXPECT_FALSE(filter.counters().speed_used);
      EXPECT_EQ(filter.counters().nis_speed, 0.0);
      EXPECT_TRUE(filter.counters().gnss_used || filter.counters().rejected_gnss > 0);
    }
  }
  EXPECT_EQ(filter.counters().rejected_speed, 0u);
  ASSERT_TRUE(estimate.state.allFinite());
  // 20 s on GNSS only: speed is observed through the position increments (0.03 m noise over
  // 0.2 s); its error stays well below the speed sensor's own 0.1 m/s.
  EXPECT_LT(std::abs(estimate.state(st::v) - vehicle.truth()(st::v)), 0.1);
  EXPECT_LT(testing::position_error_m(estimate.state, vehicle.truth()), 0.1);
}

TEST(EkfMeasurements, KeepsYawContinuousThroughSeveralFullTurns) {
  testing::SyntheticVehicleOptions truth_options;
  truth_options.seed = 41;
  testing::Excitation circle;
  circle.tractor_steer_amplitude_rad = 0.0;
  circle.trailer_steer_amplitude_rad = 0.0;
  circle.hydrostat_amplitude_pct = 0.0;
  testing::SyntheticVehicle vehicle(truth_options, circle);
  model::InputVector turn(0.4, 0.0, 60.0);  // ~0.26 rad/s at 0.9 m/s.
  Ekf filter(EkfOptions{}, model::VehicleConstants{});
  runtime::Estimate estimate;
  (void)filter.feedback(vehicle.measurement(), vehicle.previous_command(), estimate);
  for (int step = 1; step <= 400; ++step) {  // 80 s.
    vehicle.advance_with(turn);
    ASSERT_TRUE(
        filter.feedback(vehicle.measurement(), vehicle.previous_command(), estimate).usable());
  }
  EXPECT_GT(estimate.state(st::psit), 4.0 * std::numbers::pi) << "more than two turns, unwrapped";
  // Steady-state heading std is ~0.02 rad; 0.1 rad is 5 sigma.
  EXPECT_NEAR(estimate.state(st::psit), vehicle.truth()(st::psit), 0.1);
  EXPECT_NEAR(estimate.state(st::psii), vehicle.truth()(st::psii), 0.1);
}

/// Dead-reckoning error after 5 s without GNSS when the actuators do not follow the command.
double dropout_error_with_actuator_bias(PredictionInput prediction_input) {
  testing::SyntheticVehicleOptions truth_options;
  truth_options.process_position_m_per_sqrt_s = 0.0;
  truth_options.process_yaw_rad_per_sqrt_s = 0.0;
  truth_options.process_speed_mps_per_sqrt_s = 0.0;
  truth_options.seed = 51;
  testing::SyntheticVehicle vehicle(truth_options);
  EkfOptions options;
  options.prediction_input = prediction_input;
  Ekf filter(options, model::VehicleConstants{});
  runtime::Estimate estimate;
  (void)filter.feedback(vehicle.measurement(), vehicle.previous_command(), estimate);
  for (int step = 1; step <= 125; ++step) {
    vehicle.advance();
    // The steering actuator sits 0.1 rad off the command (e.g. a valve offset): the measured
    // position (what the vehicle did) differs from the command the controller sent.
    runtime::Command command = vehicle.previous_command();
    command.input(model::input::delta_t) -= 0.1;
    runtime::Measurement measurement = vehicle.measurement();
    if (step > 100) {
      for (int channel : {out::xt, out::yt, out::xi, out::yi}) measurement.valid[channel] = false;
    }
    (void)filter.feedback(measurement, command, estimate);
  }
  return testing::position_error_m(estimate.state, vehicle.truth());
}

TEST(EkfMeasurements, MeasuredPredictionInputFollowsActuatorsThatDeviateFromTheCommand) {
  const double measured_m = dropout_error_with_actuator_bias(PredictionInput::measured);
  const double commanded_m = dropout_error_with_actuator_bias(PredictionInput::commanded);
  std::cout << "dead-reckoning error, measured input: " << measured_m
            << " m, commanded input: " << commanded_m << " m\n";
  // 0.1 rad of steering error turns the predicted path by ~0.06 rad/s: after 5 s the
  // commanded-input prediction is off by decimetres, the measured one stays at the
  // dropout level (< 0.15 m, see the dropout test).
  EXPECT_LT(measured_m, 0.15);
  EXPECT_GT(commanded_m, 2.0 * measured_m);
}

TEST(EkfMeasurements, NonFiniteResultResetsTheFilterVisiblyAndReinitialisesOnTheNextFix) {
  testing::SyntheticVehicle vehicle(testing::SyntheticVehicleOptions{.seed = 61});
  EkfOptions options;
  options.prediction_input = PredictionInput::commanded;
  Ekf filter(options, model::VehicleConstants{});
  runtime::Estimate estimate;
  (void)filter.feedback(vehicle.measurement(), vehicle.previous_command(), estimate);
  vehicle.advance();
  runtime::Command broken = vehicle.previous_command();
  broken.input(model::input::delta_t) = kNaN;
  estimate.time_s = -1.0;
  const runtime::TickStatus status = filter.feedback(vehicle.measurement(), broken, estimate);
  EXPECT_EQ(status.code, runtime::TickCode::failed);
  EXPECT_EQ(status.message, "non-finite estimate: filter reset");
  EXPECT_EQ(filter.counters().resets, 1u);
  EXPECT_FALSE(filter.initialised());
  EXPECT_EQ(estimate.time_s, -1.0) << "a failed feedback publishes nothing";

  vehicle.advance();
  EXPECT_EQ(filter.feedback(vehicle.measurement(), vehicle.previous_command(), estimate).code,
            runtime::TickCode::ok);
  EXPECT_TRUE(filter.initialised());
  EXPECT_TRUE(estimate.state.allFinite());
  EXPECT_EQ(filter.counters().resets, 1u);
}

}  // namespace
}  // namespace furrow::ekf
