#pragma once
// What the actuators hold at t_k, the start of every prediction. A lagged, rate-limited
// actuator does not hold the last command: the sim's steering needs 0.2 s to cover half a
// small step and 2.4 s from stop to stop. The observer runs the actuator model
//   a' = clamp((c - a) / T, -R, R)    (furrow/model/actuator_response.hpp, over one control
//                                      period, from the last command c)
// and corrects it by the measured positions: a = a_pred + g (y - a_pred), so the prediction
// starts from where the actuator is without taking the measurement's noise at full weight.

#include <array>

#include "furrow/model/vehicle_layout.hpp"
#include "furrow/nmpc/nmpc_settings.hpp"
#include "furrow/runtime/signals.hpp"

namespace furrow::nmpc {

class ActuatorObserver {
 public:
  ActuatorObserver() = default;
  ActuatorObserver(const NmpcSettings& settings, double period_s);

  /// Forget the held positions; the next update starts from the measurement (or the command).
  void reset() noexcept { initialised_ = false; }

  /// The positions at this tick, given this tick's measurement (may be null or lack the
  /// actuator outputs) and the command written at the previous tick.
  model::InputVector update(const runtime::Measurement* measurement,
                            const model::InputVector& previous_command) noexcept;

 private:
  std::array<ActuatorLag, 3> lags_{};
  ActuatorStart start_ = ActuatorStart::observer;
  double gain_ = 1.0;
  double period_s_ = 0.0;
  bool initialised_ = false;
  model::InputVector held_ = model::InputVector::Zero();
};

}  // namespace furrow::nmpc
