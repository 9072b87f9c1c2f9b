// A 5 s GNSS dropout: the filter keeps predicting on the model and the wheel speed, stays
// close to the truth, and reconverges without rejecting the returning fixes.

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>

#include "furrow/ekf/ekf.hpp"
#include "synthetic_vehicle.hpp"

namespace furrow::ekf {
namespace {

namespace out = model::output;

TEST(EkfDropout, DeadReckonsThroughAFiveSecondGnssDropoutAndReconverges) {
  // A vehicle that follows the model exactly (no process noise), so the dead-reckoning error
  // comes from the estimate's error when the fixes stop.
  testing::SyntheticVehicleOptions truth_options;
  truth_options.process_position_m_per_sqrt_s = 0.0;
  truth_options.process_yaw_rad_per_sqrt_s = 0.0;
  truth_options.process_speed_mps_per_sqrt_s = 0.0;
  truth_options.seed = 21;
  testing::SyntheticVehicle vehicle(truth_options);
  Ekf filter(EkfOptions{}, model::VehicleConstants{});
  runtime::Estimate estimate;
  (void)filter.feedback(vehicle.measurement(), vehicle.previous_command(), estimate);

  constexpr int kDropoutStart = 100;  // 20 s in.
  constexpr int kDropoutLength = 25;  // 5 s.
  constexpr int kDropoutEnd = kDropoutStart + kDropoutLength;
  double error_at_dropout_end_m = 0.0;
  double position_std_at_dropout_end_m = 0.0;
  for (int step = 1; step <= kDropoutEnd + 25; ++step) {
    vehicle.advance();
    runtime::Measurement measurement = vehicle.measurement();
    const bool dropped = step >= kDropoutStart && step < kDropoutEnd;
    if (dropped) {
      for (int channel : {out::xt, out::yt, out::xi, out::yi}) {
        measurement.valid[channel] = false;
        measurement.values(channel) = std::numeric_limits<double>::quiet_NaN();  // Never read.
      }
    }
    const runtime::TickStatus status =
        filter.feedback(measurement, vehicle.previous_command(), estimate);
    if (dropped) {
      EXPECT_EQ(status.code, runtime::TickCode::degraded);
      EXPECT_EQ(status.message, "no gnss fix: dead reckoning");
      EXPECT_FALSE(filter.counters().gnss_used);
      EXPECT_TRUE(filter.counters().speed_used);
      EXPECT_EQ(filter.counters().nis_gnss, 0.0);
      ASSERT_TRUE(estimate.state.allFinite());
    }
    if (step == kDropoutEnd - 1) {
      error_at_dropout_end_m = testing::position_error_m(estimate.state, vehicle.truth());
      position_std_at_dropout_end_m = std::sqrt(filter.covariance()(0, 0));
    }
  }
  std::cout << "error at the end of the dropout: " << error_at_dropout_end_m
            << " m (filter's own std " << position_std_at_dropout_end_m << " m)\n";
  std::cout << "error 5 s after the fixes return: "
            << testing::position_error_m(estimate.state, vehicle.truth()) << " m\n";
  // Heading error at the dropout's start is ~0.01-0.02 rad; over the ~5 m driven it moves the
  // position by <= 0.1 m, plus the 0.02 m position error: 0.15 m bounds it with margin.
  EXPECT_LT(error_at_dropout_end_m, 0.15);
  // The filter knows it is uncertain: its covariance grew by the integrated process noise
  // (the default 0.1 m/sqrt(s) over 5 s alone gives 0.22 m).
  EXPECT_GT(position_std_at_dropout_end_m, 0.1);
  // The grown covariance keeps the returning fixes inside the gate.
  EXPECT_EQ(filter.counters().rejected_gnss, 0u);
  // Reconverged 5 s later: the filter's steady state is ~0.026 m per coordinate (Q = 0.002 m^2
  // per period against R = 0.0009 m^2); 0.08 m is ~3 sigma of either point's Euclidean error.
  EXPECT_LT(testing::position_error_m(estimate.state, vehicle.truth()), 0.08);
}

}  // namespace
}  // namespace furrow::ekf
