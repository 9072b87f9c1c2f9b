#pragma once
// Where the actuators are now. The simulated vehicle's actuators (docs/sim.md) follow their
// targets with a first-order lag whose speed is capped by a rate limit, so on a big step the
// steering sits far from its command for a second or more; the LMPC predicts from where they are.
// The observer steps the lag model (furrow/model/actuator_response.hpp) under the command written
// last tick and blends the result with the measured positions (y's delta^t, delta^i, HP, each with
// its own noise).

#include "furrow/lmpc/input_transform.hpp"
#include "furrow/lmpc/lmpc_settings.hpp"
#include "furrow/model/vehicle_layout.hpp"
#include "furrow/runtime/signals.hpp"

namespace furrow::lmpc {

class ActuatorObserver {
 public:
  void configure(const ActuatorModels& models, const ActuatorBounds& bounds, double period_s);
  /// Forgets the positions: the next update starts from the measurement (or 0 without one).
  void reset() noexcept {
    initialised_ = false;
    positions_.setZero();
  }

  /// Positions (delta^t, delta^i, HP) now, after `previous` was written a period ago. Either
  /// pointer may be null; a position whose measurement is absent or invalid is the model's.
  const model::InputVector& update(const runtime::Command* previous,
                                   const runtime::Measurement* measurement) noexcept;
  const model::InputVector& positions() const noexcept { return positions_; }

 private:
  model::InputVector targets_of(const runtime::Command& command) const noexcept;

  ActuatorModel models_[model::kInputSize]{};
  double lower_[model::kInputSize]{};
  double upper_[model::kInputSize]{};
  double gain_ = 0.3;
  double period_s_ = 0.2;
  bool initialised_ = false;
  model::InputVector positions_ = model::InputVector::Zero();
};

}  // namespace furrow::lmpc
