#pragma once
// What flows between hardware, estimator and controller on each tick. Fixed-size, so passing
// them around never allocates.

#include <array>
#include <cstdint>

#include "furrow/model/vehicle_layout.hpp"

namespace furrow::runtime {

/// One sample of the outputs y (paper eq. 5), with a validity flag per output: a GNSS dropout
/// clears xt, yt, xi, yi; a driver that lacks a sensor never sets it.
struct Measurement {
  double time_s = 0.0;
  model::OutputVector values = model::OutputVector::Zero();
  std::array<bool, model::kOutputSize> valid{};

  bool gnss_valid() const noexcept {
    return valid[model::output::xt] && valid[model::output::yt] && valid[model::output::xi] &&
           valid[model::output::yi];
  }
};

/// What every estimator publishes, so any controller takes any estimator.
struct Estimate {
  double time_s = 0.0;
  model::StateVector state = model::StateVector::Zero();
  /// (mu, kappa, eta, beta). Estimators that do not learn traction publish mu = kappa = eta = 1.
  model::ParameterVector parameters = model::ParameterVector::Zero();
  /// True when the estimator learns traction, so controllers may choose to use it.
  bool traction_estimated = false;
};

enum class CommandMode : std::uint8_t { run = 0, safe_stop = 1 };

/// u = (delta^t rad, delta^i rad, HP %) sent to the actuators.
struct Command {
  model::InputVector input = model::InputVector::Zero();
  CommandMode mode = CommandMode::run;
};

/// Ground truth, only from simulated hardware.
struct TruthSample {
  model::StateVector state = model::StateVector::Zero();
  model::ParameterVector parameters = model::ParameterVector::Zero();
};

}  // namespace furrow::runtime
