#pragma once
// The LMPC's configuration (its member initialisers are the defaults: paper eq. 13 and
// Sec. IV-B), the parameters bound to it and the checks a schema cannot express.

#include <array>
#include <string>
#include <vector>

#include "furrow/runtime/parameter_binding.hpp"
#include "furrow/runtime/plugin.hpp"
#include "furrow/runtime/status.hpp"

namespace furrow::lmpc {

/// The condensed QP by the dual active-set method (lmpc_qp.hpp); the other qp_solver choices are
/// core/ocp's interior point backends (ocp::qp_solver_names).
inline constexpr const char* kActiveSetSolver = "condensed_active_set";

enum class TrailerPose { hitch_geometry, estimate };

/// How the trailer's virtual input becomes delta^i (docs/lmpc.md, "Trailer steering").
enum class TrailerSteering {
  /// Steer the wheel's heading: psi^i' = psi^L' - delta^i', with the link's yaw rate psi^L' from
  /// eq. (1) at the measured beta; delta^i moves by one period of the difference.
  wheel_heading,
  /// The paper's inverse: sin(eta delta^i + beta) from the wanted yaw rate of eq. (1).
  yaw_rate,
};

/// One actuator as the controller models it, the simulated vehicle's model (docs/sim.md): its
/// position follows the target with a first-order lag whose speed is capped by the rate limit.
struct ActuatorModel {
  double time_constant_s = 0.3;  ///< Lag; 0: the prediction takes the command as applied.
  double rate_limit = 0.5;       ///< rad/s for the steering, %/s for the hydrostat.
};

/// The three actuators' models (defaults: the simulated vehicle's).
struct ActuatorModels {
  ActuatorModel tractor_steering{0.3, 0.5};
  ActuatorModel trailer_steering{0.3, 0.5};
  ActuatorModel hydrostat{0.2, 50.0};
  /// Weight of the measured actuator positions against the lag model's prediction, per tick.
  double measurement_gain = 0.3;
};

struct LmpcSettings {
  double horizon_s = 3.0;  ///< t_h; N = round(horizon_s / period_s) intervals.
  /// Q on (z - z_r), z = (x^t, y^t, w cos psi^t, w sin psi^t, x^i, y^i, w cos psi^i, w sin psi^i).
  std::array<double, 8> state_weights{1.0, 1.0, 0.0, 0.0, 0.01, 0.0, 0.0, 0.0};
  double terminal_weight_factor = 10.0;  ///< S = terminal_weight_factor * Q.
  /// R on the change of u_z between samples.
  std::array<double, 4> input_change_weights{1.0, 1.0, 0.01, 0.01};
  double max_velocity_mps = 2.0;  ///< |z3|, |z4|, |z7|, |z8| <= this over the horizon.
  /// "condensed_active_set" (the condensed QP, dual active set), "riccati_ipm", "sparse_ipm".
  std::string qp_solver = "condensed_active_set";
  /// Interior point backends: try the precomputed unconstrained optimum first; the QP solver
  /// runs when a bound binds.
  bool unconstrained_first = true;
  /// condensed_active_set: start from the previous tick's active set, shifted by one stage.
  bool warm_start = true;
  /// Per tick: interior point iterations, or active-set adds plus drops.
  int qp_max_iterations = 100;
  double qp_tolerance = 1e-8;
  /// Below this ground speed steering is held at the previous command (w^2 divides). 0.3 m/s
  /// is 3 sigma of the paper's wheel-speed noise, so a vehicle at rest does not steer on noise.
  double min_steering_speed_mps = 0.3;
  bool use_traction_estimates = false;
  /// Where the trailer's pose (x^i, y^i, psi^i) comes from: the tractor's pose, beta and the
  /// last commanded delta^i through the hitch geometry, or the estimator's trailer states.
  TrailerPose trailer_pose = TrailerPose::hitch_geometry;
  TrailerSteering trailer_steering = TrailerSteering::wheel_heading;
  ActuatorModels actuators{};
  /// From the standing start the steering is held straight until the vehicle has driven this
  /// far: at rest the heading is unobservable and needs a stretch of track to be found.
  double start_hold_distance_m = 1.0;
  /// The tractor's across-track weight input_change_weights[1] holds at this ground speed and
  /// full side traction; at w and kappa it is scaled by (this / (w sqrt(kappa)))^4, so it weighs
  /// the same change of steering angle at every speed and traction (the across-track virtual
  /// input is w^2 tan(kappa delta^t) / L^t). 0: not scheduled.
  double steering_weight_speed_mps = 1.0;
  /// Share of each tick's position residual the drift d takes (offset-free tracking); 0: off.
  double drift_gain = 0.05;
};

/// Every parameter, declared once and bound to its member of LmpcSettings (whose initialisers
/// are the defaults).
const runtime::ParameterBinding<LmpcSettings>& lmpc_binding();

runtime::ParameterSchema lmpc_schema();

/// What the schema cannot express, each issue naming its key: R > 0, a horizon of at least one
/// control period.
std::vector<runtime::ParameterIssue> lmpc_settings_issues(const LmpcSettings& settings,
                                                          double period_s);

/// Reads `parameters` (absent keys: their defaults) into `settings` and checks the result
/// (lmpc_settings_issues); every issue names its key. `settings` is set only when there are none.
std::vector<runtime::ParameterIssue> read_lmpc_settings(const runtime::ParameterSet& parameters,
                                                        double period_s, LmpcSettings& settings);

}  // namespace furrow::lmpc
