#pragma once
// How a lagged, rate-limited actuator moves (the simulated vehicle's model, docs/sim.md):
//   a' = clamp((target - a) / T, -R, R).
// Controllers predict their actuators with it from where they are; this is its exact solution
// over an interval under a constant target, so that no one integrates it twice.

#include <algorithm>
#include <cmath>

namespace furrow::model {

/// The position `elapsed_s` after `position` under a constant `target`. Rate-limited while the
/// gap exceeds R T, then the pure lag; with T = 0 it moves at R until it arrives.
inline double lagged_actuator_position(double position, double target, double rate_limit_per_s,
                                       double time_constant_s, double elapsed_s) noexcept {
  const double gap = target - position;
  const double side = gap < 0.0 ? -1.0 : 1.0;
  const double rate = rate_limit_per_s;
  if (!(time_constant_s > 0.0)) return position + side * std::min(std::abs(gap), rate * elapsed_s);
  const double ramp_s = std::max(0.0, std::abs(gap) - rate * time_constant_s) / rate;
  if (ramp_s >= elapsed_s) return position + side * rate * elapsed_s;
  const double after_ramp = position + side * rate * ramp_s;
  return target - (target - after_ramp) * std::exp(-(elapsed_s - ramp_s) / time_constant_s);
}

}  // namespace furrow::model
