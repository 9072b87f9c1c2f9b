#include "furrow/sim/tractor_trailer_plant.hpp"

#include <algorithm>
#include <cmath>

#include "furrow/model/hitch_geometry.hpp"

namespace furrow::sim {

TractorTrailerPlant::TractorTrailerPlant(const model::VehicleConstants& vehicle,
                                         const ActuatorSettings& actuators) noexcept
    : vehicle_(vehicle),
      tractor_steering_(actuators.tractor_steering),
      trailer_steering_(actuators.trailer_steering),
      hydrostat_(actuators.hydrostat) {}

PlantState TractorTrailerPlant::derivative(const PlantState& z, const ActuatorTargets& targets,
                                           const Traction& traction) const noexcept {
  const double l_t = vehicle_.tractor_wheelbase_m;
  const double l_d = vehicle_.hitch_offset_m;
  const double l_i = vehicle_.trailer_length_m;

  const double ground_speed = traction.mu * z(plant::v);
  const double delta_t = z(plant::delta_t);
  const double delta_i = z(plant::delta_i);
  const double delta_i_rate = trailer_steering_.rate(delta_i, targets.delta_i_rad);
  const double beta = z(plant::psit) - z(plant::psid);
  const double effective_joint = traction.eta * delta_i;
  const double tractor_yaw_rate = ground_speed * std::tan(traction.kappa * delta_t) / l_t;

  double hinged_yaw_rate = 0.0;
  if (vehicle_.hitch_layout == model::HitchLayout::forward) {
    // The hinge moves with the tractor (rear-wheel speed plus L^d times its yaw rate); the
    // trailer wheel, steered by eta delta^i against the body, does not slide sideways
    // (docs/sim.md, "Forward hitch").
    const double articulation = beta + effective_joint;
    hinged_yaw_rate =
        (ground_speed * std::sin(articulation) + l_d * tractor_yaw_rate * std::cos(articulation)) /
        (l_i * std::cos(effective_joint));
  } else {
    // No lateral slip of the trailer wheel relative to the direction psi^d - eta delta^i
    // (docs/sim.md, "Drawbar").
    const double slip_angle = (1.0 - traction.eta) * delta_i;
    const double lever_m = l_i * std::cos(slip_angle) + l_d * std::cos(effective_joint);
    hinged_yaw_rate = (ground_speed * std::sin(beta + effective_joint) +
                       delta_i_rate * l_i * std::cos(slip_angle)) /
                      lever_m;
  }

  PlantState dz;
  dz(plant::xt) = ground_speed * std::cos(z(plant::psit));
  dz(plant::yt) = ground_speed * std::sin(z(plant::psit));
  dz(plant::psit) = tractor_yaw_rate;
  dz(plant::psid) = hinged_yaw_rate;
  dz(plant::v) = (-z(plant::v) + vehicle_.hydrostat_gain_mps_per_pct * z(plant::hp)) /
                 vehicle_.speed_time_constant_s;
  dz(plant::delta_t) = tractor_steering_.rate(delta_t, targets.delta_t_rad);
  dz(plant::delta_i) = delta_i_rate;
  dz(plant::hp) = hydrostat_.rate(z(plant::hp), targets.hp_pct);
  return dz;
}

void TractorTrailerPlant::step(PlantState& z, const ActuatorTargets& targets,
                               const Traction& traction, double dt_s) const noexcept {
  const PlantState k1 = derivative(z, targets, traction);
  const PlantState k2 = derivative(z + 0.5 * dt_s * k1, targets, traction);
  const PlantState k3 = derivative(z + 0.5 * dt_s * k2, targets, traction);
  const PlantState k4 = derivative(z + dt_s * k3, targets, traction);
  z += dt_s / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);

  z(plant::v) = std::max(z(plant::v), 0.0);
  z(plant::delta_t) = tractor_steering_.saturate(z(plant::delta_t));
  z(plant::delta_i) = trailer_steering_.saturate(z(plant::delta_i));
  z(plant::hp) = hydrostat_.saturate(z(plant::hp));
}

ActuatorTargets TractorTrailerPlant::targets_for(const model::InputVector& input) const noexcept {
  return {tractor_steering_.saturate(input(model::input::delta_t)),
          trailer_steering_.saturate(input(model::input::delta_i)),
          hydrostat_.saturate(input(model::input::hp))};
}

bool TractorTrailerPlant::within_range(const model::InputVector& input) const noexcept {
  constexpr double kTolerance = 1e-9;
  const LaggedActuator* actuators[] = {&tractor_steering_, &trailer_steering_, &hydrostat_};
  for (int j = 0; j < model::kInputSize; ++j) {
    const ActuatorLimits& limits = actuators[j]->limits();
    const double value = input(j);
    // Written so that NaN fails both comparisons and counts as out of range.
    if (!(value >= limits.minimum - kTolerance && value <= limits.maximum + kTolerance)) {
      return false;
    }
  }
  return true;
}

ActuatorTargets TractorTrailerPlant::safe_stop_targets(const PlantState& z) const noexcept {
  return {z(plant::delta_t), z(plant::delta_i), hydrostat_.saturate(0.0)};
}

PlantState TractorTrailerPlant::aligned_state(double x_m, double y_m, double psi_rad,
                                              double speed_mps) const noexcept {
  PlantState z = PlantState::Zero();
  z(plant::xt) = x_m;
  z(plant::yt) = y_m;
  z(plant::psit) = psi_rad;
  z(plant::psid) = psi_rad;
  z(plant::v) = std::max(speed_mps, 0.0);
  z(plant::hp) = hydrostat_.saturate(z(plant::v) / vehicle_.hydrostat_gain_mps_per_pct);
  return z;
}

double TractorTrailerPlant::beta_rad(const PlantState& z) noexcept {
  return z(plant::psit) - z(plant::psid);
}

double TractorTrailerPlant::trailer_yaw_rad(const PlantState& z) noexcept {
  return z(plant::psid) - z(plant::delta_i);
}

Eigen::Vector2d TractorTrailerPlant::trailer_wheel_m(const PlantState& z) const noexcept {
  return model::trailer_wheel_m(z(plant::xt), z(plant::yt), z(plant::psit), beta_rad(z),
                                z(plant::delta_i), vehicle_);
}

model::StateVector TractorTrailerPlant::model_state(const PlantState& z) const noexcept {
  const Eigen::Vector2d trailer = trailer_wheel_m(z);
  model::StateVector x;
  x(model::state::xt) = z(plant::xt);
  x(model::state::yt) = z(plant::yt);
  x(model::state::psit) = z(plant::psit);
  x(model::state::xi) = trailer.x();
  x(model::state::yi) = trailer.y();
  x(model::state::psii) = trailer_yaw_rad(z);
  x(model::state::v) = z(plant::v);
  return x;
}

}  // namespace furrow::sim
