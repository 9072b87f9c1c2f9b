#pragma once
// Every option of the "nmpc" controller (its member initialisers are the defaults: the paper's
// eq. 9 and Sec. III-B), the parameters bound to them and the checks a schema cannot express.

#include <array>
#include <string>
#include <vector>

#include "furrow/ocp/vehicle_kinematics.hpp"
#include "furrow/runtime/parameter_binding.hpp"
#include "furrow/runtime/plugin.hpp"
#include "furrow/runtime/status.hpp"

namespace furrow::nmpc {

enum class NlpSolver { rti, ipopt };

/// Where each prediction takes the actuator positions at t_k from (z_0's u_prev part).
enum class ActuatorStart {
  /// The actuator model run from the last command, corrected by the measured positions.
  observer,
  /// The measured positions as they are (the last command where a measurement is missing).
  measurement,
  /// The last command, as if the actuators followed it at once.
  command,
};

/// One actuator as the simulated vehicle's LaggedActuator: a' = clamp((c - a) / T, -R, R).
struct ActuatorLag {
  double time_constant_s = 0.3;
  double rate_limit_per_s = 0.5;  ///< rad/s for the steering, %/s for the hydrostat.
};

struct NmpcSettings {
  /// Q on (x^t, y^t, psi^t, x^i, y^i, psi^i, v) - reference, per shooting node.
  std::array<double, 7> state_weight{2, 2, 0, 4, 4, 0, 0};
  /// S on the terminal node: 10 Q.
  std::array<double, 7> terminal_weight{20, 20, 0, 40, 40, 0, 0};
  /// R on (d delta^t, d delta^i, d HP) per interval.
  std::array<double, 3> input_rate_weight{7, 7, 0.0007};
  /// On (delta^t, delta^i, HP - v_ref / K) per node; not in eq. (9), so 0 by default.
  std::array<double, 3> input_weight{0, 0, 0};
  /// beta over the horizon: the hitch link's yaw as the trailer-yaw state (link_yaw), the
  /// estimate held (parameter, the paper) or psi^t - psi^i - delta^i per node (state).
  ocp::ArticulationSource articulation = ocp::ArticulationSource::link_yaw;
  /// z_0's trailer position: from the hitch geometry (tractor pose, beta, delta^i) or the
  /// estimate's own.
  bool trailer_from_hitch = true;
  double tractor_steer_max_rad = 35.0 * 3.14159265358979323846 / 180.0;
  double trailer_steer_max_rad = 25.0 * 3.14159265358979323846 / 180.0;
  double hydrostat_min_pct = 0.0;
  double hydrostat_max_pct = 100.0;
  /// (tractor steering, trailer steering, hydrostat): the simulated vehicle's actuators.
  std::array<ActuatorLag, 3> actuators{{{0.3, 0.5}, {0.3, 0.5}, {0.2, 50.0}}};
  ActuatorStart actuator_start = ActuatorStart::observer;
  /// Share of the measurement's surprise the observer takes per tick (1: the measurement).
  double actuator_measurement_gain = 0.5;
  double horizon_s = 3.0;
  int intervals = 15;
  int integrator_steps = 1;
  NlpSolver solver = NlpSolver::rti;
  std::string qp_solver = "riccati_ipm";
  int qp_max_iterations = 30;
  double qp_tolerance = 1e-6;
  /// Wall-time budget of each tick's QP (QpSolverOptions::max_time_us); 0: none.
  double qp_max_time_us = 0.0;
  /// Start each QP from the last QP's multipliers shifted with the iterate (RtiSolver).
  bool qp_warm_start = true;
  /// Where the QP of every qp_record_every-th tick goes (docs/qp-file-format.md, a QP sequence
  /// file written when the run ends); empty: nothing is recorded.
  std::string qp_record_file;
  int qp_record_every = 1;
  int qp_record_max = 1000;  ///< QPs kept at most (memory allocated at configure).
  int ipopt_max_iterations = 200;
  double ipopt_tolerance = 1e-8;
  /// Re-initialise the guess by a rollout from x_hat when the estimate jumps by more than this
  /// fraction of (predicted tractor path length over the horizon + recovery_scale_m).
  double recovery_jump_ratio = 0.3;
  double recovery_scale_m = 0.5;
  /// ... or when a yaw angle jumps by more than this.
  double recovery_yaw_jump_rad = 0.35;

  double interval_s() const noexcept { return horizon_s / intervals; }
};

namespace keys {
inline constexpr const char* kStateWeight = "weights.state";
inline constexpr const char* kTerminalWeight = "weights.terminal";
inline constexpr const char* kInputRateWeight = "weights.input_rate";
inline constexpr const char* kInputWeight = "weights.input";
inline constexpr const char* kArticulation = "model.articulation";
inline constexpr const char* kTrailerStart = "model.trailer_start";
inline constexpr const char* kTractorSteerMax = "bounds.tractor_steer_max_rad";
inline constexpr const char* kTrailerSteerMax = "bounds.trailer_steer_max_rad";
inline constexpr const char* kHydrostatMin = "bounds.hydrostat_min_pct";
inline constexpr const char* kHydrostatMax = "bounds.hydrostat_max_pct";
inline constexpr const char* kTractorSteerRate = "actuators.tractor_steering.rate_limit_rad_per_s";
inline constexpr const char* kTractorSteerLag = "actuators.tractor_steering.time_constant_s";
inline constexpr const char* kTrailerSteerRate = "actuators.trailer_steering.rate_limit_rad_per_s";
inline constexpr const char* kTrailerSteerLag = "actuators.trailer_steering.time_constant_s";
inline constexpr const char* kHydrostatRate = "actuators.hydrostat.rate_limit_pct_per_s";
inline constexpr const char* kHydrostatLag = "actuators.hydrostat.time_constant_s";
inline constexpr const char* kActuatorStart = "actuators.start";
inline constexpr const char* kActuatorGain = "actuators.measurement_gain";
inline constexpr const char* kHorizon = "horizon_s";
inline constexpr const char* kIntervals = "intervals";
inline constexpr const char* kIntegratorSteps = "integrator_steps";
inline constexpr const char* kSolver = "solver";
inline constexpr const char* kQpSolver = "qp_solver";
inline constexpr const char* kQpMaxIterations = "qp.max_iterations";
inline constexpr const char* kQpTolerance = "qp.tolerance";
inline constexpr const char* kQpWarmStart = "qp.warm_start";
inline constexpr const char* kQpMaxTime = "qp.max_time_us";
inline constexpr const char* kQpRecordFile = "qp.record_file";
inline constexpr const char* kQpRecordEvery = "qp.record_every";
inline constexpr const char* kQpRecordMax = "qp.record_max";
inline constexpr const char* kIpoptMaxIterations = "ipopt.max_iterations";
inline constexpr const char* kIpoptTolerance = "ipopt.tolerance";
inline constexpr const char* kRecoveryJumpRatio = "recovery.jump_ratio";
inline constexpr const char* kRecoveryScale = "recovery.scale_m";
inline constexpr const char* kRecoveryYawJump = "recovery.yaw_jump_rad";
}  // namespace keys

/// Every parameter, declared once and bound to its member of NmpcSettings (whose initialisers
/// are the defaults).
const runtime::ParameterBinding<NmpcSettings>& nmpc_binding();

runtime::ParameterSchema nmpc_parameter_schema();

/// What the schema cannot express, each issue naming its key: R > 0, the hydrostat bounds in
/// order, the control period a whole number of shooting intervals (the warm start shifts by
/// whole intervals), lags the RK4 step can integrate, a QP record only with the RTI.
std::vector<runtime::ParameterIssue> settings_issues(const NmpcSettings& settings, double period_s);

/// Reads `parameters` (absent keys: their defaults) into `settings` and checks the result
/// (settings_issues); every issue names its key. `settings` is set only when there are none.
std::vector<runtime::ParameterIssue> read_settings_issues(const runtime::ParameterSet& parameters,
                                                          double period_s, NmpcSettings& settings);

/// read_settings_issues as one error ("nmpc: key: message; ...").
runtime::Status read_settings(const runtime::ParameterSet& parameters, double period_s,
                              NmpcSettings& settings);

}  // namespace furrow::nmpc
