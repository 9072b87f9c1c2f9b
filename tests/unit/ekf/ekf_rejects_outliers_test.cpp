// The Mahalanobis gates reject outliers, count each rejection, and keep the estimate on course.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>

#include "furrow/ekf/ekf.hpp"
#include "synthetic_vehicle.hpp"

namespace furrow::ekf {
namespace {

namespace out = model::output;

TEST(EkfOutliers, RejectsAOneSecondGnssBurstOfThreeMetresAndCountsEachSample) {
  testing::SyntheticVehicleOptions truth_options;
  truth_options.seed = 7;
  testing::SyntheticVehicle vehicle(truth_options);
  Ekf filter(EkfOptions{}, model::VehicleConstants{});
  runtime::Estimate estimate;
  ASSERT_EQ(filter.feedback(vehicle.measurement(), vehicle.previous_command(), estimate).code,
            runtime::TickCode::ok);

  constexpr int kBurstStart = 100;  // 20 s in.
  constexpr int kBurstLength = 5;   // 1 s at 0.2 s.
  std::uint64_t rejected_before_burst = 0;
  double worst_error_m = 0.0;
  for (int step = 1; step <= 150; ++step) {
    vehicle.advance();
    runtime::Measurement measurement = vehicle.measurement();
    const bool in_burst = step >= kBurstStart && step < kBurstStart + kBurstLength;
    if (step == kBurstStart) rejected_before_burst = filter.counters().rejected_gnss;
    if (in_burst) {
      // A receiver jump: both antennas 3 m east.
      measurement.values(out::xt) += 3.0;
      measurement.values(out::xi) += 3.0;
    }
    const runtime::TickStatus status =
        filter.feedback(measurement, vehicle.previous_command(), estimate);
    if (in_burst) {
      EXPECT_EQ(status.code, runtime::TickCode::degraded) << "step " << step;
      EXPECT_EQ(status.message, "gnss rejected by innovation gate");
      EXPECT_FALSE(filter.counters().gnss_used);
      // 3 m over a GNSS sigma of 0.03 m: NIS in the thousands, far above the 18.47 gate.
      EXPECT_GT(filter.counters().nis_gnss, 1000.0);
    }
    if (step >= kBurstStart) {
      worst_error_m =
          std::max(worst_error_m, testing::position_error_m(estimate.state, vehicle.truth()));
    }
    if (step == kBurstStart + kBurstLength) {
      EXPECT_TRUE(filter.counters().gnss_used) << "the first clean fix after the burst is fused";
    }
  }
  EXPECT_EQ(filter.counters().rejected_gnss - rejected_before_burst,
            static_cast<std::uint64_t>(kBurstLength));
  // One second of dead reckoning with measured speed: process noise alone gives
  // 0.05 m/sqrt(s) * 1 s^0.5 = 0.05 m per coordinate (1 sigma); heading error (~0.02 rad) over
  // 1 m travelled adds 0.02 m. 0.2 m is about 3 sigma of the Euclidean error.
  std::cout << "worst position error from the burst on: " << worst_error_m << " m\n";
  EXPECT_LT(worst_error_m, 0.2);
}

TEST(EkfOutliers, RestartsFromTheFixAfterTwoSecondsOfRejectionsOfAPersistentJump) {
  testing::SyntheticVehicleOptions truth_options;
  truth_options.seed = 9;
  // Driving straight keeps the vehicle aligned, the case in which the antenna vector gives the
  // heading at the restart exactly. (Eq. (1) does not hold the hitch geometry, so after long
  // turns its trailer point drifts away from where a real trailer's antenna would be.)
  testing::Excitation straight;
  straight.tractor_steer_amplitude_rad = 0.0;
  straight.trailer_steer_amplitude_rad = 0.0;
  testing::SyntheticVehicle vehicle(truth_options, straight);
  Ekf filter(EkfOptions{}, model::VehicleConstants{});
  runtime::Estimate estimate;
  (void)filter.feedback(vehicle.measurement(), vehicle.previous_command(), estimate);
  for (int step = 1; step <= 50; ++step) {
    vehicle.advance();
    (void)filter.feedback(vehicle.measurement(), vehicle.previous_command(), estimate);
  }
  const std::uint64_t rejected_before = filter.counters().rejected_gnss;
  // From now on the receiver reports a solution 3 m north: the filter cannot tell it from the
  // truth, so after `reinitialise_after_rejections` (10) rejections it follows the fixes.
  auto shifted = [&vehicle] {
    runtime::Measurement measurement = vehicle.measurement();
    measurement.values(out::yt) += 3.0;
    measurement.values(out::yi) += 3.0;
    return measurement;
  };
  for (int step = 1; step <= 9; ++step) {
    vehicle.advance();
    EXPECT_EQ(filter.feedback(shifted(), vehicle.previous_command(), estimate).message,
              "gnss rejected by innovation gate");
  }
  vehicle.advance();
  EXPECT_EQ(filter.feedback(shifted(), vehicle.previous_command(), estimate).message,
            "gnss rejected repeatedly: restarted from fix");
  EXPECT_EQ(filter.counters().rejected_gnss - rejected_before, 10u);
  EXPECT_EQ(filter.counters().reinitialisations, 1u);
  for (int step = 1; step <= 25; ++step) {
    vehicle.advance();
    (void)filter.feedback(shifted(), vehicle.previous_command(), estimate);
  }
  // The new fixes are fused. While the headings converge from the antenna-vector guess (std
  // 0.5 rad) the linearisation is poor and an isolated fix may still fail the gate, but never
  // ten in a row again.
  EXPECT_EQ(filter.counters().reinitialisations, 1u);
  EXPECT_LE(filter.counters().rejected_gnss - rejected_before, 12u);
  EXPECT_TRUE(filter.counters().gnss_used);
  // 5 s after the restart the estimate tracks the shifted solution at the GNSS level
  // (bound as in the dropout test).
  model::StateVector shifted_truth = vehicle.truth();
  shifted_truth(model::state::yt) += 3.0;
  shifted_truth(model::state::yi) += 3.0;
  EXPECT_LT(testing::position_error_m(estimate.state, shifted_truth), 0.08);
}

TEST(EkfOutliers, RestartKeepsTheYawOnTheTurnOfThePreviousEstimate) {
  testing::SyntheticVehicleOptions truth_options;
  truth_options.seed = 13;
  testing::Excitation none;
  none.tractor_steer_amplitude_rad = 0.0;
  none.trailer_steer_amplitude_rad = 0.0;
  none.hydrostat_amplitude_pct = 0.0;
  testing::SyntheticVehicle vehicle(truth_options, none);
  const model::InputVector turn(0.4, 0.0, 60.0);  // ~0.26 rad/s: two laps in 60 s.
  Ekf filter(EkfOptions{}, model::VehicleConstants{});
  runtime::Estimate estimate;
  (void)filter.feedback(vehicle.measurement(), vehicle.previous_command(), estimate);
  for (int step = 1; step <= 300; ++step) {
    vehicle.advance_with(turn);
    (void)filter.feedback(vehicle.measurement(), vehicle.previous_command(), estimate);
  }
  double trailer_yaw_before_rad = 0.0;
  for (int step = 1; step <= 10; ++step) {  // Ten rejected fixes: the tenth restarts.
    trailer_yaw_before_rad = filter.state()(model::state::psii);
    vehicle.advance_with(turn);
    runtime::Measurement shifted = vehicle.measurement();
    shifted.values(out::xt) -= 3.0;
    shifted.values(out::xi) -= 3.0;
    (void)filter.feedback(shifted, vehicle.previous_command(), estimate);
  }
  ASSERT_EQ(filter.counters().reinitialisations, 1u);
  ASSERT_GT(trailer_yaw_before_rad, 4.0 * std::numbers::pi);
  // The restart takes the antenna vector's direction on the turn nearest to the previous
  // estimate (atan2 alone would land in (-pi, pi], more than 3 pi away). How far within pi it
  // lands depends on the antenna vector, which eq. (1)'s truth does not keep rigid.
  EXPECT_LE(std::abs(filter.state()(model::state::psii) - trailer_yaw_before_rad),
            std::numbers::pi);
  EXPECT_NEAR(filter.state()(model::state::psit) - filter.state()(model::state::psii),
              vehicle.measurement().values(out::beta), 1e-12);
}

TEST(EkfOutliers, RejectsASpeedSpikeAndCountsIt) {
  testing::SyntheticVehicle vehicle(testing::SyntheticVehicleOptions{.seed = 11});
  Ekf filter(EkfOptions{}, model::VehicleConstants{});
  runtime::Estimate estimate;
  (void)filter.feedback(vehicle.measurement(), vehicle.previous_command(), estimate);
  for (int step = 1; step <= 60; ++step) {
    vehicle.advance();
    (void)filter.feedback(vehicle.measurement(), vehicle.previous_command(), estimate);
  }
  const std::uint64_t rejected_before = filter.counters().rejected_speed;
  vehicle.advance();
  runtime::Measurement spike = vehicle.measurement();
  spike.values(out::v) += 2.0;  // 20 sigma of the wheel-speed sensor.
  const runtime::TickStatus status = filter.feedback(spike, vehicle.previous_command(), estimate);
  EXPECT_EQ(status.code, runtime::TickCode::degraded);
  EXPECT_EQ(status.message, "speed rejected by innovation gate");
  EXPECT_EQ(filter.counters().rejected_speed, rejected_before + 1);
  EXPECT_FALSE(filter.counters().speed_used);
  EXPECT_TRUE(filter.counters().gnss_used);
  // The rejected spike did not pull the speed: error stays within 3 sigma of the estimate.
  EXPECT_LT(std::abs(estimate.state(model::state::v) - vehicle.truth()(model::state::v)),
            3.0 * std::sqrt(filter.covariance()(model::state::v, model::state::v)));
}

TEST(EkfOutliers, GateThresholdsAreTheChiSquareQuantilesOfEachGroupDimension) {
  const Ekf filter(EkfOptions{}, model::VehicleConstants{});
  // chi2 quantiles at 0.999 (standard tables): 4 dof 18.467, 1 dof 10.828.
  EXPECT_NEAR(filter.gnss_gate().threshold(), 18.467, 1e-3);
  EXPECT_NEAR(filter.speed_gate().threshold(), 10.828, 1e-3);
  EkfOptions ungated;
  ungated.gating_enabled = false;
  const Ekf open_filter(ungated, model::VehicleConstants{});
  EXPECT_TRUE(std::isinf(open_filter.gnss_gate().threshold()));
  EXPECT_TRUE(open_filter.speed_gate().accepts(1e12));
}

}  // namespace
}  // namespace furrow::ekf
