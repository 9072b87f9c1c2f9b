#include "furrow/sim/lagged_actuator.hpp"

#include <algorithm>

namespace furrow::sim {

double LaggedActuator::saturate(double command) const noexcept {
  return std::clamp(command, limits_.minimum, limits_.maximum);
}

double LaggedActuator::rate(double position, double target) const noexcept {
  const double lag_rate = (target - position) / limits_.time_constant_s;
  return std::clamp(lag_rate, -limits_.rate_limit_per_s, limits_.rate_limit_per_s);
}

}  // namespace furrow::sim
