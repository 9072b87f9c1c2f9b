#pragma once
// Everything the filter is configured with, in SI units (the member initialisers are the
// plugin's defaults), and the checks its schema cannot express. Messages name the plugin's
// parameter keys (see keys below and docs/ekf.md).

#include <vector>

#include "furrow/runtime/plugin.hpp"
#include "furrow/runtime/status.hpp"

namespace furrow::ekf {

/// Which input drives the prediction over (t_{k-1}, t_k].
enum class PredictionInput {
  measured,   ///< Actuator positions reported in y_k (falls back to u_{k-1} per invalid channel).
  commanded,  ///< The previous command u_{k-1}.
};

/// What the filter does with the traction coefficients mu, kappa, eta.
enum class TractionMode {
  estimated,  ///< Augmented random-walk states, kept in their bounds (docs/ekf.md "Traction").
  fixed,      ///< The paper's EKF: fixed at mu = kappa = eta = 1.
};

/// Parameter keys, relative to the estimator's table.
namespace keys {
inline constexpr const char* kPredictionInput = "prediction_input";
inline constexpr const char* kTraction = "traction";
inline constexpr const char* kRk4Substeps = "integration.rk4_substeps";
inline constexpr const char* kProcessPosition = "noise.process_position_m_per_sqrt_s";
inline constexpr const char* kProcessYaw = "noise.process_yaw_rad_per_sqrt_s";
inline constexpr const char* kProcessSpeed = "noise.process_speed_mps_per_sqrt_s";
inline constexpr const char* kProcessMu = "noise.process_mu_per_sqrt_s";
inline constexpr const char* kProcessKappa = "noise.process_kappa_per_sqrt_s";
inline constexpr const char* kProcessEta = "noise.process_eta_per_sqrt_s";
inline constexpr const char* kGnssPosition = "noise.gnss_position_m";
inline constexpr const char* kSpeed = "noise.speed_mps";
inline constexpr const char* kInitialPosition = "initial.position_std_m";
inline constexpr const char* kInitialYaw = "initial.yaw_std_rad";
inline constexpr const char* kInitialSpeed = "initial.speed_std_mps";
inline constexpr const char* kInitialTraction = "initial.traction";
inline constexpr const char* kInitialTractionStd = "initial.traction_std";
inline constexpr const char* kTractionMin = "bounds.traction_min";
inline constexpr const char* kTractionMax = "bounds.traction_max";
inline constexpr const char* kHoldUnexcited = "excitation.hold_unexcited";
inline constexpr const char* kHoldBelow = "excitation.hold_below";
inline constexpr const char* kEtaFollowsKappa = "excitation.unexcited_eta_follows_kappa_s";
inline constexpr const char* kExcitationSpeed = "excitation.speed_mps";
inline constexpr const char* kExcitationYawRate = "excitation.yaw_rate_rad_per_s";
inline constexpr const char* kExcitationSteeringTime = "excitation.steering_time_constant_s";
inline constexpr const char* kGatingEnabled = "gating.enabled";
inline constexpr const char* kGateProbability = "gating.probability";
inline constexpr const char* kReinitialiseAfter = "gating.reinitialise_after_rejections";
}  // namespace keys

struct EkfOptions {
  double period_s = 0.2;  ///< Prediction horizon of one feedback; the run's control period.
  int rk4_substeps = 1;
  PredictionInput prediction_input = PredictionInput::measured;
  TractionMode traction = TractionMode::estimated;

  /// Process noise as white-noise intensities: each period adds a zero-mean Gaussian with
  /// variance std^2 * period_s to the state (positions, yaws, wheel speed).
  /// The defaults cover what the model leaves out (slip down to mu = 0.8, the real hitch
  /// geometry, actuator lag within a period): on the simulated wet figure-8, 0.05 let the
  /// estimate drift out of its gate; 0.1 fuses every fix.
  double process_position_m_per_sqrt_s = 0.1;
  double process_yaw_rad_per_sqrt_s = 0.03;
  double process_speed_mps_per_sqrt_s = 0.1;

  /// The traction's random walk (estimated mode): variance std^2 * period_s per period, times
  /// the data's excitation of each coefficient (see the excitation keys below).
  double process_mu_per_sqrt_s = 0.02;
  double process_kappa_per_sqrt_s = 0.05;
  double process_eta_per_sqrt_s = 0.2;

  /// Measurement noise standard deviations (paper Sec. III-A: 0.03 m, 0.1 m/s).
  double gnss_position_std_m = 0.03;
  double speed_std_mps = 0.1;

  /// Initial standard deviations around the first GNSS fix.
  double initial_position_std_m = 0.05;
  double initial_yaw_std_rad = 0.5;
  double initial_speed_std_mps = 0.2;
  /// The traction at the first fix and its standard deviation (each coefficient).
  double initial_traction = 1.0;
  double initial_traction_std = 0.1;

  /// Bounds of mu, kappa and eta, kept by projecting the estimate after every update. Above 0:
  /// at mu = 0 the model does not move and nothing could bring the estimate back.
  double traction_min = 0.1;
  double traction_max = 1.0;

  /// Forget (add random-walk noise to) a traction coefficient only as far as the data excite it
  /// (furrow/estimators/traction_excitation.hpp): on a straight kappa and eta hold what the last
  /// curve taught. false: the full random walk on every tick.
  bool hold_unexcited = true;
  /// Below this excitation a coefficient is held against the updates too (a consider parameter).
  double hold_below_excitation = 0.25;
  double excitation_speed_mps = 0.3;
  double excitation_yaw_rate_rad_per_s = 0.05;
  /// Time constant of the mean steering the excitation sees (the NMHE's window mean).
  double excitation_steering_time_constant_s = 3.0;
  /// While eta is held (the trailer's steering does not excite it) and kappa is not, the
  /// prediction relaxes eta towards kappa with this time constant: the trailer's wheels run on
  /// the ground the tractor's do, so an unexcited eta follows what the tractor learns of it
  /// instead of keeping the last ground's value. 0: off (eta is only held).
  double unexcited_eta_follows_kappa_s = 3.0;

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
inline constexpr double kMinTractionBound = 0.01;
inline constexpr double kMinGateProbability = 0.5;
inline constexpr double kMaxGateProbability = 0.999999;

/// What the schema cannot express, each issue naming its key: a control period > 0, the
/// traction bounds in order, the initial traction within them.
std::vector<runtime::ParameterIssue> relation_issues(const EkfOptions& options);

/// Ok, or every issue of options built in code: the schema's ranges (ekf_binding) and
/// relation_issues, as one error ("ekf: key: message; ...").
runtime::Status validate(const EkfOptions& options);

}  // namespace furrow::ekf
