// TractorTrailerPlant with the drawbar layout: tractor kinematics, hitch geometry, towed-trailer
// dynamics and the no-lateral-slip constraint of the trailer wheel that docs/sim.md derives.
// The forward layout has its own file (forward_hitch_plant_test.cpp).
#include "furrow/sim/tractor_trailer_plant.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "plant_test_support.hpp"

namespace furrow::sim {
namespace {

using testing::circumradius;
using testing::run;

constexpr double kStep = testing::kPlantStepS;
// L^t 1.4, L^i 1.3, L^d 1.1, tau 2.05, K 0.016.
const model::VehicleConstants kVehicle{.hitch_layout = model::HitchLayout::drawbar};

Eigen::Vector2d tractor_position(const PlantState& z) {
  return {z(plant::xt), z(plant::yt)};
}

TEST(TractorTrailerPlant, StraightDriveSettlesAtWheelSpeedKHpAndGroundSpeedMuTimesThat) {
  const TractorTrailerPlant plant(kVehicle, ActuatorSettings{});
  PlantState z = plant.aligned_state(0.0, 0.0, 0.0, 0.0);
  const Traction traction{0.7, 1.0, 1.0};
  run(plant, z, {0.0, 0.0, 50.0}, traction, 40.0);
  // After 40 s (19.5 tau) the wheel speed is within 0.8 e^-19 of K HP = 0.8 m/s.
  EXPECT_NEAR(z(plant::v), 0.016 * 50.0, 1e-7);
  const double x_before = z(plant::xt);
  run(plant, z, {0.0, 0.0, 50.0}, traction, 1.0);
  EXPECT_NEAR(z(plant::xt) - x_before, 0.7 * 0.8, 1e-7);  // Ground speed mu K HP over 1 s.
  EXPECT_NEAR(z(plant::yt), 0.0, 1e-12);
  EXPECT_NEAR(TractorTrailerPlant::beta_rad(z), 0.0, 1e-12);
}

TEST(TractorTrailerPlant, SteadyTurnRadiusIsWheelbaseOverTanKappaDeltaWhateverMu) {
  const TractorTrailerPlant plant(kVehicle, ActuatorSettings{});
  for (const double mu : {1.0, 0.5}) {
    PlantState z = plant.aligned_state(0.0, 0.0, 0.0, 1.0);
    const Traction traction{mu, 0.8, 1.0};
    const ActuatorTargets targets{0.3, 0.0, 62.5};  // HP holds v = 1 m/s.
    run(plant, z, targets, traction, 30.0);
    const double expected_radius = kVehicle.tractor_wheelbase_m / std::tan(0.8 * 0.3);
    const Eigen::Vector2d a = tractor_position(z);
    run(plant, z, targets, traction, 2.0);
    const Eigen::Vector2d b = tractor_position(z);
    run(plant, z, targets, traction, 2.0);
    const Eigen::Vector2d c = tractor_position(z);
    // RK4 at 10 ms on a 5.7 m circle: position errors ~1e-9 m, so 1e-6 m is generous.
    EXPECT_NEAR(circumradius(a, b, c), expected_radius, 1e-6) << "mu " << mu;
    // Yaw rate scales with mu: mu v tan(kappa delta) / L^t.
    const PlantState dz = plant.derivative(z, targets, traction);
    EXPECT_NEAR(dz(plant::psit), mu * 1.0 * std::tan(0.24) / 1.4, 1e-9) << "mu " << mu;
  }
}

TEST(TractorTrailerPlant, TrailerOfftracksInsideTheTractorsCircleAsTheHitchGeometryRequires) {
  const TractorTrailerPlant plant(kVehicle, ActuatorSettings{});
  PlantState z = plant.aligned_state(0.0, 0.0, 0.0, 1.0);
  const ActuatorTargets targets{0.3, 0.0, 62.5};
  run(plant, z, targets, {1.0, 1.0, 1.0}, 60.0);
  // With delta^i = 0 the drawbar and trailer form one bar of L^d + L^i = 2.4 m that is tangent
  // to the trailer wheel's circle: R_t^2 = R_i^2 + 2.4^2.
  const double tractor_radius = 1.4 / std::tan(0.3);
  const double trailer_radius = std::sqrt(tractor_radius * tractor_radius - 2.4 * 2.4);
  const Eigen::Vector2d a = plant.trailer_wheel_m(z);
  run(plant, z, targets, {1.0, 1.0, 1.0}, 2.0);
  const Eigen::Vector2d b = plant.trailer_wheel_m(z);
  run(plant, z, targets, {1.0, 1.0, 1.0}, 2.0);
  const Eigen::Vector2d c = plant.trailer_wheel_m(z);
  // 60 s = 13 relaxation lengths of the trailer's transient: converged to ~1e-6 m.
  EXPECT_NEAR(circumradius(a, b, c), trailer_radius, 1e-5);
  // Steady beta: sin(beta) = 2.4 / R_t.
  EXPECT_NEAR(std::sin(TractorTrailerPlant::beta_rad(z)), 2.4 / tractor_radius, 1e-6);
}

TEST(TractorTrailerPlant, TowedTrailerAlignsBehindAsTheClosedFormPredicts) {
  const TractorTrailerPlant plant(kVehicle, ActuatorSettings{});
  // Straight tractor, delta^i = 0, eta = 1: beta' = -mu v sin(beta) / (L^d + L^i), a
  // relaxation length of 2.4 m.
  const PlantState z = testing::expect_hitch_angle_relaxes(plant, 0.4, 2.4, 15);
  // 12 m driven = 5 trailer lengths: the trailer is behind the tractor within a few mm.
  const Eigen::Vector2d trailer = plant.trailer_wheel_m(z);
  EXPECT_NEAR(trailer.y(), 0.0, 1e-2);
  EXPECT_NEAR(z(plant::xt) - trailer.x(), 2.4, 1e-4);
}

TEST(TractorTrailerPlant, TrailerWheelKeepsTheHitchDistanceWhileItsJointMoves) {
  const TractorTrailerPlant plant(kVehicle, ActuatorSettings{});
  PlantState z = plant.aligned_state(0.0, 0.0, 0.0, 1.0);
  for (int k = 0; k < 1000; ++k) {
    const double target_i = 0.4 * std::sin(0.01 * k);
    plant.step(z, {0.2, target_i, 62.5}, {0.9, 0.9, 0.8}, kStep);
    const Eigen::Vector2d rj1 = tractor_position(z);
    const double delta_i = z(plant::delta_i);
    // Law of cosines on RJ1-RJ2-wheel, with the angle pi - delta^i at RJ2.
    const double expected = std::sqrt(1.1 * 1.1 + 1.3 * 1.3 + 2 * 1.1 * 1.3 * std::cos(delta_i));
    ASSERT_NEAR((rj1 - plant.trailer_wheel_m(z)).norm(), expected, 1e-12) << "step " << k;
  }
}

TEST(TractorTrailerPlant, TrailerWheelSlipsSidewaysOnlyByTheAngleOneMinusEtaTimesDeltaI) {
  const TractorTrailerPlant plant(kVehicle, ActuatorSettings{});
  PlantState z = plant.aligned_state(0.0, 0.0, 0.3, 1.2);
  const Traction traction{0.85, 0.9, 0.7};
  double worst_lateral_mps = 0.0;
  double smallest_speed_mps = 1e9;
  for (int k = 0; k < 800; ++k) {
    // Both steering joints keep moving (the trailer joint at up to its 0.5 rad/s limit).
    const ActuatorTargets targets{0.3 * std::sin(0.013 * k), 0.4 * std::sin(0.021 * k + 1.0), 75.0};
    plant.step(z, targets, traction, kStep);
    if (k % 40 != 0) continue;
    // Velocity of the trailer wheel by central differences of its geometric position over
    // +-h RK4 steps (truncation O(h^2) ~ 1e-8 m/s).
    const double h = 1e-4;
    PlantState ahead = z, behind = z;
    plant.step(ahead, targets, traction, h);
    plant.step(behind, targets, traction, -h);
    const Eigen::Vector2d velocity =
        (plant.trailer_wheel_m(ahead) - plant.trailer_wheel_m(behind)) / (2 * h);
    const double direction = z(plant::psid) - traction.eta * z(plant::delta_i);
    const Eigen::Vector2d normal(-std::sin(direction), std::cos(direction));
    worst_lateral_mps = std::max(worst_lateral_mps, std::abs(velocity.dot(normal)));
    smallest_speed_mps = std::min(smallest_speed_mps, velocity.norm());
  }
  EXPECT_GT(smallest_speed_mps, 0.3);  // The wheel does roll, so the check is not vacuous.
  EXPECT_LT(worst_lateral_mps, 1e-6);
}

TEST(TractorTrailerPlant, ReportsTruthInTheControllersStateLayout) {
  const TractorTrailerPlant plant(kVehicle, ActuatorSettings{});
  PlantState z = plant.aligned_state(2.0, 3.0, 0.5, 1.5);
  z(plant::psid) = 0.4;
  z(plant::delta_i) = 0.1;
  const model::StateVector x = plant.model_state(z);
  EXPECT_EQ(x(model::state::xt), 2.0);
  EXPECT_EQ(x(model::state::yt), 3.0);
  EXPECT_EQ(x(model::state::psit), 0.5);
  EXPECT_DOUBLE_EQ(x(model::state::psii), 0.3);
  EXPECT_DOUBLE_EQ(x(model::state::xi), 2.0 - 1.1 * std::cos(0.4) - 1.3 * std::cos(0.3));
  EXPECT_DOUBLE_EQ(x(model::state::yi), 3.0 - 1.1 * std::sin(0.4) - 1.3 * std::sin(0.3));
  EXPECT_EQ(x(model::state::v), 1.5);
  EXPECT_DOUBLE_EQ(TractorTrailerPlant::beta_rad(z), 0.1);
  // The aligned start holds its speed: HP = v / K.
  EXPECT_DOUBLE_EQ(z(plant::hp), 1.5 / 0.016);
}

}  // namespace
}  // namespace furrow::sim
