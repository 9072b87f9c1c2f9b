#pragma once
// Everything the filter is configured with, in SI units, and its validation. The option
// names in messages are the plugin's parameter keys (see keys below and docs/ekf.md).

#include "furrow/runtime/status.hpp"

namespace furrow::ekf {

/// Which input drives the prediction over (t_{k-1}, t_k].
enum class PredictionInput {
  measured,   ///< Actuator positions reported in y_k (falls back to u_{k-1} per invalid channel).
  commanded,  ///< The previous command u_{k-1}.
};

/// Parameter keys, relative to the estimator's table.
namespace keys {
inline constexpr const char* kPredictionInput = "prediction_input";
inline constexpr const char* kRk4Substeps = "integration.rk4_substeps";
inline constexpr const char* kProcessPosition = "noise.process_position_m_per_sqrt_s";
inline constexpr const char* kProcessYaw = "noise.process_yaw_rad_per_sqrt_s";
inline constexpr const char* kProcessSpeed = "noise.process_speed_mps_per_sqrt_s";
inline constexpr const char* kGnssPosition = "noise.gnss_position_m";
inline constexpr const char* kSpeed = "noise.speed_mps";
inline constexpr const char* kInitialPosition = "initial.position_std_m";
inline constexpr const char* kInitialYaw = "initial.yaw_std_rad";
inline constexpr const char* kInitialSpeed = "initial.speed_std_mps";
inline constexpr const char* kGatingEnabled = "gating.enabled";
inline constexpr const char* kGateProbability = "gating.probability";
inline constexpr const char* kReinitialiseAfter = "gating.reinitialise_after_rejections";
}  // namespace keys

struct EkfOptions {
  double period_s = 0.2;  ///< Prediction horizon of one feedback; the run's control period.
  int rk4_substeps = 1;
  PredictionInput prediction_input = PredictionInput::measured;

  /// Process noise as white-noise intensities: each period adds a zero-mean Gaussian with
  /// variance std^2 * period_s to the state (positions, yaws, wheel speed).
  /// The defaults cover what the model leaves out (slip down to mu = 0.8, the real hitch
  /// geometry, actuator lag within a period): on the simulated wet figure-8, 0.05 let the
  /// estimate drift out of its gate; 0.1 fuses every fix.
  double process_position_m_per_sqrt_s = 0.1;
  double process_yaw_rad_per_sqrt_s = 0.1;
  double process_speed_mps_per_sqrt_s = 0.1;

  /// Measurement noise standard deviations (paper Sec. III-A: 0.03 m, 0.1 m/s).
  double gnss_position_std_m = 0.03;
  double speed_std_mps = 0.1;

  /// Initial standard deviations around the first GNSS fix.
  double initial_position_std_m = 0.05;
  double initial_yaw_std_rad = 0.5;
  double initial_speed_std_mps = 0.2;

  bool gating_enabled = true;
  /// Probability that a consistent filter's innovation passes its group's gate.
  double gate_probability = 0.999;
  /// Consecutive GNSS rejections after which the filter restarts from the current fix, so an
  /// estimate that drifted outside its own gate (or a persistent GNSS jump) cannot lock the
  /// filter out for good; 0 never restarts. 10 is 2 s at the paper's 0.2 s period.
  int reinitialise_after_rejections = 10;
};

inline constexpr int kMaxRk4Substeps = 64;
inline constexpr int kMaxReinitialiseAfterRejections = 1000000;
inline constexpr double kMinStd = 1e-6;
inline constexpr double kMinGateProbability = 0.5;
inline constexpr double kMaxGateProbability = 0.999999;

/// Ok, or an error naming the first offending key, its value and the violated bound.
runtime::Status validate(const EkfOptions& options);

}  // namespace furrow::ekf
