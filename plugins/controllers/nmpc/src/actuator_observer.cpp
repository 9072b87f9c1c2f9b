#include "furrow/nmpc/actuator_observer.hpp"

#include <algorithm>
#include <cmath>

namespace furrow::nmpc {

double advance_actuator(double position, double command, const ActuatorLag& lag,
                        double elapsed_s) noexcept {
  const double gap = command - position;
  const double direction = gap < 0.0 ? -1.0 : 1.0;
  const double rate = lag.rate_limit_per_s;
  // Rate-limited while |gap| / T > R, i.e. until the gap has shrunk to R T; a lag after that.
  const double ramp_s = std::max(0.0, std::abs(gap) - rate * lag.time_constant_s) / rate;
  if (ramp_s >= elapsed_s) return position + direction * rate * elapsed_s;
  const double after_ramp = position + direction * rate * ramp_s;
  if (!(lag.time_constant_s > 0.0)) return command;
  return command - (command - after_ramp) * std::exp(-(elapsed_s - ramp_s) / lag.time_constant_s);
}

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
        initialised_ ? advance_actuator(held_(i), previous_command(i), lags_[i], period_s_)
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
