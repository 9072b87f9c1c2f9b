#include "furrow/nmpc/actuator_observer.hpp"

#include <cmath>

#include "furrow/model/actuator_response.hpp"

namespace furrow::nmpc {

ActuatorObserver::ActuatorObserver(const NmpcSettings& settings, double period_s)
    : lags_(settings.actuators),
      start_(settings.actuator_start),
      gain_(settings.actuator_measurement_gain),
      period_s_(period_s) {}

model::InputVector ActuatorObserver::update(const runtime::Measurement* measurement,
                                            const model::InputVector& previous_command) noexcept {
  if (start_ == ActuatorStart::command) return previous_command;
  constexpr int kFirstActuatorOutput = model::output::delta_t;
  for (int i = 0; i < model::kInputSize; ++i) {
    const int output = kFirstActuatorOutput + i;
    const bool measured = measurement != nullptr && measurement->valid[output] &&
                          std::isfinite(measurement->values(output));
    const double predicted =
        initialised_ ? model::lagged_actuator_position(held_(i), previous_command(i),
                                                       lags_[i].rate_limit_per_s,
                                                       lags_[i].time_constant_s, period_s_)
                     : previous_command(i);
    if (!measured) {
      held_(i) = predicted;
    } else if (!initialised_ || start_ == ActuatorStart::measurement) {
      held_(i) = measurement->values(output);
    } else {
      held_(i) = predicted + gain_ * (measurement->values(output) - predicted);
    }
  }
  initialised_ = true;
  return held_;
}

}  // namespace furrow::nmpc
