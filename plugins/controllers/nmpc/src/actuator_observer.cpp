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

double command_for(double position, double goal, const ActuatorLag& lag,
                   double elapsed_s) noexcept {
  const double step = goal - position;
  const double direction = step < 0.0 ? -1.0 : 1.0;
  const double rate = lag.rate_limit_per_s;
  const double reach = rate * elapsed_s;
  if (!(lag.time_constant_s > 0.0)) {
    return position + direction * std::min(std::abs(step), reach);
  }
  const double lag_gap = std::abs(step) / (1.0 - std::exp(-elapsed_s / lag.time_constant_s));
  const double ramp_gap = rate * lag.time_constant_s;  // beyond it the rate limit binds
  if (lag_gap <= ramp_gap) return position + direction * lag_gap;
  // Ramp then lag: the distance covered grows with the gap, from below |step| at ramp_gap to
  // `reach` at ramp_gap + reach; bisect for |step| (clamped to what the limit allows).
  double low = ramp_gap;
  double high = ramp_gap + reach;
  if (std::abs(step) >= reach) return position + direction * high;
  for (int i = 0; i < 40; ++i) {
    const double gap = 0.5 * (low + high);
    const double covered = std::abs(advance_actuator(0.0, gap, lag, elapsed_s));
    (covered < std::abs(step) ? low : high) = gap;
  }
  return position + direction * 0.5 * (low + high);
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

model::InputVector ActuatorObserver::command_towards(
    const model::InputVector& positions, const model::InputVector& goal) const noexcept {
  if (start_ == ActuatorStart::command) return goal;
  model::InputVector command;
  for (int i = 0; i < model::kInputSize; ++i) {
    command(i) = command_for(positions(i), goal(i), lags_[i], period_s_);
  }
  return command;
}

}  // namespace furrow::nmpc
