#pragma once
// The simulated vehicle's physics: a tractor, a trailer hinged to it in one of the two hitch
// layouts (forward hinge or drawbar), a trailer wheel that slips sideways only through eta,
// actuators with lag and rate limits and the wheel-speed (hydrostat) dynamics. A rigid
// mechanism, not the controllers' model (paper eq. 1); docs/sim.md derives it.

#include <Eigen/Core>

#include "furrow/model/vehicle_constants.hpp"
#include "furrow/model/vehicle_layout.hpp"
#include "furrow/sim/lagged_actuator.hpp"
#include "furrow/sim/traction_profile.hpp"

namespace furrow::sim {

inline constexpr int kPlantStateSize = 8;

/// z = (x^t m, y^t m, psi^t rad, psi^d rad, v m/s, delta^t rad, delta^i rad, HP %): tractor
/// pose at its rear wheel, yaw of the part hinged at the hitch (the trailer body for the
/// forward layout, the drawbar for the drawbar layout), wheel speed and the actual actuator
/// positions.
namespace plant {
enum Index : int { xt = 0, yt, psit, psid, v, delta_t, delta_i, hp };
}

using PlantState = Eigen::Matrix<double, kPlantStateSize, 1>;

/// What the actuators are driven towards (already saturated).
struct ActuatorTargets {
  double delta_t_rad = 0.0;
  double delta_i_rad = 0.0;
  double hp_pct = 0.0;
};

struct ActuatorSettings {
  ActuatorLimits tractor_steering{0.3, 0.5, -0.6108652381980153, 0.6108652381980153};
  ActuatorLimits trailer_steering{0.3, 0.5, -0.4363323129985824, 0.4363323129985824};
  ActuatorLimits hydrostat{0.2, 50.0, 0.0, 100.0};
};

class TractorTrailerPlant {
 public:
  TractorTrailerPlant(const model::VehicleConstants& vehicle,
                      const ActuatorSettings& actuators) noexcept;

  /// dz/dt under the given targets and traction.
  PlantState derivative(const PlantState& z, const ActuatorTargets& targets,
                        const Traction& traction) const noexcept;
  /// One classical RK4 step of dt seconds with targets and traction held; keeps v >= 0 and
  /// the actuators within their limits.
  void step(PlantState& z, const ActuatorTargets& targets, const Traction& traction,
            double dt_s) const noexcept;

  /// Saturated targets for u = (delta^t, delta^i, HP).
  ActuatorTargets targets_for(const model::InputVector& input) const noexcept;
  /// True when u is finite and within every actuator's range (to 1e-9), i.e. when
  /// saturating it changes nothing.
  bool within_range(const model::InputVector& input) const noexcept;
  /// Targets that hold both steering angles where they are and bring HP to 0.
  ActuatorTargets safe_stop_targets(const PlantState& z) const noexcept;

  /// Tractor at (x, y, psi), drawbar and trailer aligned behind it, steering straight, wheel
  /// speed v and the hydrostat at the position that holds v in steady state.
  PlantState aligned_state(double x_m, double y_m, double psi_rad, double speed_mps) const noexcept;

  /// beta = psi^t - psi^d, the angle at RJ1.
  static double beta_rad(const PlantState& z) noexcept;
  /// psi^i = psi^d - delta^i.
  static double trailer_yaw_rad(const PlantState& z) noexcept;
  /// The trailer wheel (and its antenna), model::trailer_wheel_m for the vehicle's layout.
  Eigen::Vector2d trailer_wheel_m(const PlantState& z) const noexcept;
  /// (x^t, y^t, psi^t, x^i, y^i, psi^i, v) as the controllers' model lays it out.
  model::StateVector model_state(const PlantState& z) const noexcept;

  const model::VehicleConstants& vehicle() const noexcept { return vehicle_; }

 private:
  model::VehicleConstants vehicle_;
  LaggedActuator tractor_steering_;
  LaggedActuator trailer_steering_;
  LaggedActuator hydrostat_;
};

}  // namespace furrow::sim
