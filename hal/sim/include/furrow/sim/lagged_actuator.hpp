#pragma once
// One actuator of the simulated vehicle: its position follows the (saturated) target with a
// first-order lag whose speed is capped by a rate limit, as hydraulic valves and linear
// drives do.

namespace furrow::sim {

struct ActuatorLimits {
  double time_constant_s = 0.3;   ///< First-order lag.
  double rate_limit_per_s = 0.5;  ///< Largest |d position / dt|, position units per second.
  double minimum = -1.0;          ///< Saturation of target and position.
  double maximum = 1.0;
};

class LaggedActuator {
 public:
  explicit LaggedActuator(const ActuatorLimits& limits) noexcept : limits_(limits) {}

  /// The target the actuator can reach: `command` clamped to [minimum, maximum].
  double saturate(double command) const noexcept;
  /// d position / dt = clamp((target - position) / T, -rate limit, +rate limit).
  double rate(double position, double target) const noexcept;

  const ActuatorLimits& limits() const noexcept { return limits_; }

 private:
  ActuatorLimits limits_;
};

}  // namespace furrow::sim
