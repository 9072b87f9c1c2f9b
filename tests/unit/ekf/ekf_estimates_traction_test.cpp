// The EKF's traction states (docs/ekf.md "Traction"): mu, kappa and eta converge to a step of
// the truth on a curve, kappa and eta hold what was learnt on a straight, the bounds are kept
// by projection, and traction = "fixed" is the paper's EKF (1, 1, 1 whatever the ground).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>

#include "furrow/ekf/ekf.hpp"
#include "furrow/ekf/traction_projection.hpp"
#include "synthetic_vehicle.hpp"

namespace furrow::ekf {
namespace {

/// The truth's own disturbances: 0.01 m and 0.01 rad per sqrt(s) (the consistency test's 0.05
/// stands for model error, which here is the traction itself).
testing::SyntheticVehicleOptions truth_options(std::uint64_t seed, double traction = 1.0) {
  return {.process_position_m_per_sqrt_s = 0.01,
          .process_yaw_rad_per_sqrt_s = 0.01,
          .seed = seed,
          .mu = traction,
          .kappa = traction,
          .eta = traction};
}

/// A steady curve: both steering angles held, the hydrostat at 60 % (0.9 m/s at full traction).
const model::InputVector kCurve(0.25, 0.15, 60.0);

struct TractionError {
  double worst_mu = 0.0;
  double worst_kappa = 0.0;
  double worst_eta = 0.0;
  Eigen::Vector3d mean_abs = Eigen::Vector3d::Zero();  ///< mu, kappa, eta.
};

/// Drives `steps` periods of `input`, feeding the filter; the worst traction error against
/// `truth` over the ticks after `skip_steps`.
TractionError drive(testing::SyntheticVehicle& vehicle, Ekf& filter,
                    const model::InputVector& input, int steps, int skip_steps,
                    const Eigen::Vector3d& truth) {
  TractionError error;
  runtime::Estimate estimate;
  for (int step = 1; step <= steps; ++step) {
    vehicle.advance_with(input);
    EXPECT_TRUE(
        filter.feedback(vehicle.measurement(), vehicle.previous_command(), estimate).usable());
    if (step <= skip_steps) continue;
    error.mean_abs += (filter.traction() - truth).cwiseAbs() / (steps - skip_steps);
    error.worst_mu = std::max(error.worst_mu, std::abs(filter.traction()(0) - truth(0)));
    error.worst_kappa = std::max(error.worst_kappa, std::abs(filter.traction()(1) - truth(1)));
    error.worst_eta = std::max(error.worst_eta, std::abs(filter.traction()(2) - truth(2)));
  }
  return error;
}

void start(testing::SyntheticVehicle& vehicle, Ekf& filter) {
  runtime::Estimate estimate;
  ASSERT_TRUE(
      filter.feedback(vehicle.measurement(), vehicle.previous_command(), estimate).usable());
}

TEST(EkfTraction, ConvergesToAStepOfMuKappaAndEtaOnACurveWithinTenSeconds) {
  testing::SyntheticVehicle vehicle(truth_options(5));
  Ekf filter(EkfOptions{}, model::VehicleConstants{});
  start(vehicle, filter);
  drive(vehicle, filter, kCurve, 150, 150, Eigen::Vector3d::Ones());  // 30 s at full traction.
  vehicle.set_traction(0.7, 0.7, 0.7);
  // From 10 s to 20 s after the step (ticks 51..100).
  const TractionError error =
      drive(vehicle, filter, kCurve, 100, 50, Eigen::Vector3d::Constant(0.7));
  std::cout << "worst error 10-20 s after the step: mu " << error.worst_mu << ", kappa "
            << error.worst_kappa << ", eta " << error.worst_eta << "; mean "
            << error.mean_abs.transpose() << '\n';
  // Mean over 10-20 s after the step: measured 0.018, 0.043, 0.068 (seed 5). eta's bound is
  // looser than the envelope's 0.05: at 0.15 rad of trailer steering its data are weak and its
  // random walk is fast (docs/ekf.md "Traction").
  EXPECT_LE(error.mean_abs(0), 0.03);
  EXPECT_LE(error.mean_abs(1), 0.05);
  EXPECT_LE(error.mean_abs(2), 0.08);
  // Worst tick of the same window: measured 0.037, 0.075, 0.21.
  EXPECT_LE(error.worst_mu, 0.05);
  EXPECT_LE(error.worst_kappa, 0.1);
  EXPECT_LE(error.worst_eta, 0.25);
}

TEST(EkfTraction, NeverLeavesItsBoundsAndCountsTheProjections) {
  // Truth at full traction, the upper bound, on the sinusoidal excitation for 120 s, and a
  // ground at 0.3 with the lower bound raised to 0.4: every published estimate in the bounds.
  for (const double truth : {1.0, 0.3}) {
    testing::SyntheticVehicle vehicle(truth_options(13, truth));
    Ekf filter(EkfOptions{.traction_min = 0.4}, model::VehicleConstants{});
    runtime::Estimate estimate;
    start(vehicle, filter);
    for (int step = 1; step <= 600; ++step) {
      vehicle.advance();
      ASSERT_TRUE(
          filter.feedback(vehicle.measurement(), vehicle.previous_command(), estimate).usable());
      for (int i = 0; i < 3; ++i) {
        ASSERT_GE(estimate.parameters(i), 0.4) << "truth " << truth << " step " << step;
        ASSERT_LE(estimate.parameters(i), 1.0) << "truth " << truth << " step " << step;
      }
    }
    // The negative control: the updates did push beyond a bound, and the projection caught it.
    EXPECT_GT(filter.counters().projections, 0u) << "truth " << truth;
    std::cout << "truth " << truth << ": " << filter.counters().projections << " projections\n";
  }
}

TEST(EkfTraction, FixedTractionIsThePapersFilterAndIgnoresTheStep) {
  testing::SyntheticVehicle vehicle(truth_options(5));
  Ekf filter(EkfOptions{.traction = TractionMode::fixed}, model::VehicleConstants{});
  start(vehicle, filter);
  vehicle.set_traction(0.7, 0.7, 0.7);
  const TractionError error =
      drive(vehicle, filter, kCurve, 100, 50, Eigen::Vector3d::Constant(0.7));
  EXPECT_EQ(filter.traction(), Eigen::Vector3d::Ones());
  EXPECT_NEAR(error.worst_mu, 0.3, 1e-12);
  EXPECT_EQ(filter.counters().projections, 0u);
}

struct Hold {
  Eigen::Vector3d learnt;  ///< At the end of the curve.
  Eigen::Vector3d after;   ///< After the straight.
};

/// 40 s on the curve at mu = kappa = eta = 0.7, then 60 s of a straight (zero-mean steering
/// corrections) whose tractor steering sensor reads 0.02 rad off: the actuator error that a
/// straight shows more than it shows kappa.
Hold traction_over_a_straight(bool hold_unexcited) {
  testing::SyntheticVehicle vehicle(truth_options(9, 0.7));
  Ekf filter(EkfOptions{.hold_unexcited = hold_unexcited}, model::VehicleConstants{});
  runtime::Estimate estimate;
  EXPECT_TRUE(
      filter.feedback(vehicle.measurement(), vehicle.previous_command(), estimate).usable());
  drive(vehicle, filter, kCurve, 200, 200, Eigen::Vector3d::Zero());
  Hold hold{.learnt = filter.traction(), .after = {}};
  vehicle.set_steering_bias(0.02);
  for (int step = 1; step <= 300; ++step) {
    const double correction_rad = 0.03 * std::sin(2.0 * std::numbers::pi * step * 0.2 / 4.0);
    vehicle.advance_with(model::InputVector(correction_rad, 0.0, 60.0));
    EXPECT_TRUE(
        filter.feedback(vehicle.measurement(), vehicle.previous_command(), estimate).usable());
  }
  hold.after = filter.traction();
  return hold;
}

TEST(EkfTraction, HoldsKappaAndEtaOnAStraightWhereTheDataDoNotExciteThem) {
  const Hold held = traction_over_a_straight(true);
  std::cout << "learnt " << held.learnt.transpose() << ", after the straight "
            << held.after.transpose() << '\n';
  // Measured: learnt (0.683, 0.669, 0.705), after the straight (0.688, 0.655, 0.673): eta,
  // unexcited, follows kappa (docs/ekf.md "Traction"), neither drifts towards a bound.
  EXPECT_NEAR(held.learnt(1), 0.7, 0.05);
  EXPECT_NEAR(held.learnt(2), 0.7, 0.05);
  EXPECT_NEAR(held.after(1), held.learnt(1), 0.03);
  EXPECT_NEAR(held.after(2), held.learnt(2), 0.04);
  EXPECT_NEAR(held.after(2), held.after(1), 0.03);
  EXPECT_NEAR(held.after(0), 0.7, 0.03);  // mu stays excited and right.
}

TEST(EkfTraction, NegativeControlWithoutTheHoldKappaDriftsTowardsItsBoundOnTheStraight) {
  const Hold drifted = traction_over_a_straight(false);
  std::cout << "learnt " << drifted.learnt.transpose() << ", after the straight "
            << drifted.after.transpose() << '\n';
  // Measured: kappa 0.669 -> 0.404 (the full random walk lets the sensor offset pull it).
  EXPECT_LT(drifted.after(1), drifted.learnt(1) - 0.2);
}

/// eta 10-20 s after a step of the ground to 0.7 on a curve the tractor steers and the trailer
/// does not (its steering 0: eta is not excited), eta relaxing to kappa at `time_constant_s`.
TractionError unexcited_eta_after_a_step(double time_constant_s) {
  testing::SyntheticVehicle vehicle(truth_options(5));
  Ekf filter(EkfOptions{.unexcited_eta_follows_kappa_s = time_constant_s},
             model::VehicleConstants{});
  start(vehicle, filter);
  const model::InputVector tractor_steered(0.25, 0.0, 60.0);
  drive(vehicle, filter, tractor_steered, 150, 150, Eigen::Vector3d::Ones());
  vehicle.set_traction(0.7, 0.7, 0.7);
  return drive(vehicle, filter, tractor_steered, 100, 50, Eigen::Vector3d::Constant(0.7));
}

TEST(EkfTraction, AnUnexcitedEtaFollowsWhatKappaLearnsOfTheGround) {
  const TractionError tied = unexcited_eta_after_a_step(EkfOptions{}.unexcited_eta_follows_kappa_s);
  std::cout << "with the prior: mean error " << tied.mean_abs.transpose() << '\n';
  EXPECT_LE(tied.mean_abs(1), 0.05);
  EXPECT_LE(tied.mean_abs(2), 0.05);
  // Negative control: without the prior eta keeps the last ground's value, 0.3 off.
  const TractionError held = unexcited_eta_after_a_step(0.0);
  std::cout << "without: mean error " << held.mean_abs.transpose() << '\n';
  EXPECT_GT(held.mean_abs(2), 0.2);
}

}  // namespace
}  // namespace furrow::ekf
