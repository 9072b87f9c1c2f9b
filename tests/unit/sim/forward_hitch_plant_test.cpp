// TractorTrailerPlant with the forward hitch (the default layout): the trailer body hinged L^d
// ahead of the tractor's rear wheel, its steered wheel L^i behind the hinge. Checks the closed
// forms of docs/sim.md ("Forward hitch") and that eq. (1) is this mechanism's trailer yaw rate.
#include <gtest/gtest.h>

#include <cmath>

#include "furrow/model/adaptive_kinematic_model.hpp"
#include "furrow/sim/tractor_trailer_plant.hpp"
#include "plant_test_support.hpp"

namespace furrow::sim {
namespace {

using testing::circumradius;
using testing::run;

constexpr double kStep = testing::kPlantStepS;
const model::VehicleConstants kVehicle{};  // forward; L^t 1.4, L^i 1.3, L^d 1.1.

Eigen::Vector2d hinge_m(const PlantState& z) {
  return {z(plant::xt) + 1.1 * std::cos(z(plant::psit)),
          z(plant::yt) + 1.1 * std::sin(z(plant::psit))};
}

TEST(ForwardHitchPlant, IsTheDefaultLayout) {
  EXPECT_EQ(model::VehicleConstants{}.hitch_layout, model::HitchLayout::forward);
}

TEST(ForwardHitchPlant, TowedTrailerAlignsBehindAsTheClosedFormPredicts) {
  const TractorTrailerPlant plant(kVehicle, ActuatorSettings{});
  // Straight tractor, delta^i = 0, eta = 1: the hinge moves straight at mu v, so
  // beta' = -mu v sin(beta) / L^i: relaxation length L^i = 1.3 m.
  const PlantState z = testing::expect_hitch_angle_relaxes(plant, 0.4, 1.3, 10);
  // After 8 m (6 relaxation lengths) beta is below 1e-3 rad and the wheel is 0.2 m behind the
  // rear wheel (1.1 ahead, 1.3 back), off the tractor's line by exactly 1.3 sin(beta).
  const double beta = TractorTrailerPlant::beta_rad(z);
  EXPECT_LT(std::abs(beta), 1e-3);
  const Eigen::Vector2d trailer = plant.trailer_wheel_m(z);
  EXPECT_NEAR(trailer.y(), 1.3 * std::sin(beta), 1e-12);
  EXPECT_NEAR(z(plant::xt) - trailer.x(), 1.3 * std::cos(beta) - 1.1, 1e-12);
}

TEST(ForwardHitchPlant, SteadyTurnPutsTheTrailerWheelWhereTheRightAngleAtItRequires) {
  const TractorTrailerPlant plant(kVehicle, ActuatorSettings{});
  PlantState z = plant.aligned_state(0.0, 0.0, 0.0, 1.0);
  const ActuatorTargets targets{0.3, 0.0, 62.5};
  run(plant, z, targets, {1.0, 1.0, 1.0}, 60.0);
  const double tractor_radius = 1.4 / std::tan(0.3);
  const double trailer_radius = std::sqrt(tractor_radius * tractor_radius + 1.1 * 1.1 - 1.3 * 1.3);
  const Eigen::Vector2d a = plant.trailer_wheel_m(z);
  run(plant, z, targets, {1.0, 1.0, 1.0}, 2.0);
  const Eigen::Vector2d b = plant.trailer_wheel_m(z);
  run(plant, z, targets, {1.0, 1.0, 1.0}, 2.0);
  const Eigen::Vector2d c = plant.trailer_wheel_m(z);
  // 60 s is 46 relaxation lengths (1.3 m at 1 m/s): the transient is gone to rounding.
  EXPECT_NEAR(circumradius(a, b, c), trailer_radius, 1e-6);
  const double expected_beta = std::atan(1.3 / trailer_radius) - std::atan(1.1 / tractor_radius);
  EXPECT_NEAR(TractorTrailerPlant::beta_rad(z), expected_beta, 1e-7);
  EXPECT_LT(std::abs(expected_beta), 0.05);  // Small, as eq. (1)'s bounds on beta assume.
}

TEST(ForwardHitchPlant, TrailerWheelStaysLiBehindTheHingeAndSlipsOnlyByOneMinusEta) {
  const TractorTrailerPlant plant(kVehicle, ActuatorSettings{});
  PlantState z = plant.aligned_state(0.0, 0.0, 0.3, 1.2);
  const Traction traction{0.85, 0.9, 0.7};
  double worst_lateral_mps = 0.0;
  double smallest_speed_mps = 1e9;
  for (int k = 0; k < 800; ++k) {
    const ActuatorTargets targets{0.3 * std::sin(0.013 * k), 0.4 * std::sin(0.021 * k + 1.0), 75.0};
    plant.step(z, targets, traction, kStep);
    ASSERT_NEAR((hinge_m(z) - plant.trailer_wheel_m(z)).norm(), 1.3, 1e-12) << "step " << k;
    if (k % 40 != 0) continue;
    // Central differences over +-h RK4 steps: truncation O(h^2) ~ 1e-8 m/s.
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
  EXPECT_GT(smallest_speed_mps, 0.3);
  EXPECT_LT(worst_lateral_mps, 1e-6);
}

TEST(ForwardHitchPlant, EquationOneIsItsTrailerYawRateUpToTheCosineOfTheEffectiveSteer) {
  const TractorTrailerPlant plant(kVehicle, ActuatorSettings{});
  const Traction traction{0.9, 0.8, 0.7};
  for (const double delta_i : {0.0, 0.15, -0.4}) {
    PlantState z = plant.aligned_state(1.0, 2.0, 0.4, 1.1);
    z(plant::psid) = 0.4 - 0.12;  // beta = 0.12 rad
    z(plant::delta_t) = 0.25;
    z(plant::delta_i) = delta_i;
    // Targets equal to the positions: the joints do not move, so psi^i' = psi^d'.
    const PlantState dz = plant.derivative(z, {0.25, delta_i, 68.75}, traction);
    model::StateVector x = plant.model_state(z);
    model::InputVector u(0.25, delta_i, 68.75);
    model::ParameterVector p(traction.mu, traction.kappa, traction.eta, 0.12);
    const model::StateVector dx = model::derivative(x, u, p, kVehicle);
    EXPECT_NEAR(dz(plant::psid) * std::cos(traction.eta * delta_i), dx(model::state::psii), 1e-14)
        << "delta_i " << delta_i;
    EXPECT_NEAR(dz(plant::psit), dx(model::state::psit), 1e-15);
  }
}

}  // namespace
}  // namespace furrow::sim
