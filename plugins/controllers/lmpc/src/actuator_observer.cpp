#include "furrow/lmpc/actuator_observer.hpp"

#include <algorithm>
#include <cmath>

#include "furrow/model/actuator_response.hpp"

namespace furrow::lmpc {

namespace fm = furrow::model;
namespace fr = furrow::runtime;

namespace {
/// The measured output of each input (delta^t, delta^i, HP).
constexpr int kOutputOf[fm::kInputSize] = {fm::output::delta_t, fm::output::delta_i,
                                           fm::output::hp};
}  // namespace

void ActuatorObserver::configure(const ActuatorModels& models, const ActuatorBounds& bounds,
                                 double period_s) {
  models_[fm::input::delta_t] = models.tractor_steering;
  models_[fm::input::delta_i] = models.trailer_steering;
  models_[fm::input::hp] = models.hydrostat;
  lower_[fm::input::delta_t] = -bounds.max_tractor_steering_rad;
  upper_[fm::input::delta_t] = bounds.max_tractor_steering_rad;
  lower_[fm::input::delta_i] = -bounds.max_trailer_steering_rad;
  upper_[fm::input::delta_i] = bounds.max_trailer_steering_rad;
  lower_[fm::input::hp] = bounds.min_hydrostat_pct;
  upper_[fm::input::hp] = bounds.max_hydrostat_pct;
  gain_ = models.measurement_gain;
  period_s_ = period_s;
  initialised_ = false;
}

fm::InputVector ActuatorObserver::targets_of(const fr::Command& command) const noexcept {
  fm::InputVector targets = positions_;
  if (command.mode == fr::CommandMode::safe_stop) {
    // The vehicle holds its steering where it is and closes the hydrostat.
    targets(fm::input::hp) = lower_[fm::input::hp];
    return targets;
  }
  for (int i = 0; i < fm::kInputSize; ++i) {
    if (std::isfinite(command.input(i)))
      targets(i) = std::clamp(command.input(i), lower_[i], upper_[i]);
  }
  return targets;
}

const fm::InputVector& ActuatorObserver::update(const fr::Command* previous,
                                                const fr::Measurement* measurement) noexcept {
  if (initialised_ && previous != nullptr) {
    const fm::InputVector targets = targets_of(*previous);
    for (int i = 0; i < fm::kInputSize; ++i)
      positions_(i) = fm::lagged_actuator_position(positions_(i), targets(i), models_[i].rate_limit,
                                                   models_[i].time_constant_s, period_s_);
  }
  for (int i = 0; i < fm::kInputSize; ++i) {
    const int output = kOutputOf[i];
    if (measurement == nullptr || !measurement->valid[output]) continue;
    const double measured = measurement->values(output);
    if (!std::isfinite(measured)) continue;
    positions_(i) = initialised_ ? positions_(i) + gain_ * (measured - positions_(i)) : measured;
  }
  initialised_ = true;
  return positions_;
}

}  // namespace furrow::lmpc
