#include "furrow/lmpc/lmpc_settings.hpp"

#include <algorithm>
#include <cmath>

#include "furrow/ocp/qp_solver_names.hpp"

namespace furrow::lmpc {

namespace fr = furrow::runtime;

namespace {
using Binding = fr::ParameterBinding<LmpcSettings>;

/// One actuator's lag and rate limit under `prefix`; `model` picks it from the settings.
template <class Model>
void bind_actuator(Binding& b, const std::string& prefix, Model model, const char* rate_key,
                   const char* rate_unit, double max_rate, const std::string& what) {
  b.real(
      prefix + ".time_constant_s", [model](auto& s) -> auto& { return model(s).time_constant_s; },
      {0.0, 10.0}, "s", "Lag of the " + what + " in the prediction (a state of the QP); 0: none");
  b.real(
      prefix + rate_key, [model](auto& s) -> auto& { return model(s).rate_limit; },
      {1e-3, max_rate}, rate_unit,
      "Fastest the " + what + " moves: no command moves further per period");
}

std::vector<std::string> lmpc_qp_solver_names() {
  std::vector<std::string> names = {kActiveSetSolver};
  for (const std::string& name : ocp::qp_solver_names()) names.push_back(name);
  return names;
}

/// The QP: backend, first try, warm start, limits.
void bind_qp(Binding& b) {
  b.text("qp_solver", &LmpcSettings::qp_solver, lmpc_qp_solver_names(),
         "QP backend of core/ocp: the condensed QP by the dual active-set method, or the banded "
         "QP by an interior point method");
  b.boolean("unconstrained_first", &LmpcSettings::unconstrained_first,
            "Interior point backends: use the precomputed unconstrained optimum when it keeps "
            "every speed bound (then it is the QP's exact solution); else run qp_solver");
  b.boolean("warm_start", &LmpcSettings::warm_start,
            "condensed_active_set: start from the previous tick's active set shifted by one "
            "stage (false: from the unconstrained optimum)");
  b.integer("qp_max_iterations", &LmpcSettings::qp_max_iterations, {1.0, 1000.0},
            "Iteration limit per tick (interior point iterations, or active-set adds plus "
            "drops)");
  b.real("qp_tolerance", &LmpcSettings::qp_tolerance, {1e-14, 1e-2}, "",
         "KKT residual (max-norm) at which the QP counts as converged");
}

/// How the estimate and the trailer enter the linear design.
void bind_transforms(Binding& b) {
  b.real("min_steering_speed_mps", &LmpcSettings::min_steering_speed_mps, {1e-3, 2.0}, "m/s",
         "Below this ground speed the steering angles hold their previous values (the "
         "transform divides by v^2); HP still follows the linear design");
  b.boolean("use_traction_estimates", &LmpcSettings::use_traction_estimates,
            "Use mu, kappa, eta in the transforms when the estimator learns them (false: 1, the "
            "paper's version)");
  b.choice("trailer_pose", &LmpcSettings::trailer_pose,
           {{"hitch_geometry", TrailerPose::hitch_geometry}, {"estimate", TrailerPose::estimate}},
           "Trailer pose for z5..z8: from the tractor pose, beta and the last delta^i, or the "
           "estimator's x^i, y^i, psi^i");
  b.choice(
      "trailer_steering", &LmpcSettings::trailer_steering,
      {{"wheel_heading", TrailerSteering::wheel_heading}, {"yaw_rate", TrailerSteering::yaw_rate}},
      "delta^i from the trailer's virtual input: turn the wheel's heading at the wanted rate "
      "(psi^i' = psi^L' - delta^i'), or the paper's inverse of eq. (1)'s yaw rate (drives a "
      "towed trailer's steering to its stop)");
  b.real(
      "actuators.measurement_gain", [](auto& s) -> auto& { return s.actuators.measurement_gain; },
      {0.0, 1.0}, "",
      "Weight of the measured actuator positions against the lag model's prediction (1: the "
      "measurement as is)");
  b.real("start_hold_distance_m", &LmpcSettings::start_hold_distance_m, {0.0, 100.0}, "m",
         "Steering held straight from the standing start until the vehicle has driven this far "
         "(the heading is unobservable at rest); 0: off");
  b.real("steering_weight_speed_mps", &LmpcSettings::steering_weight_speed_mps, {0.0, 10.0}, "m/s",
         "Ground speed at which input_change_weights[1] (across the tractor) holds; at speed w it "
         "is scaled by (this / w)^4, the same weight on a change of steering angle at every "
         "speed; 0: not scheduled");
  b.real("drift_gain", &LmpcSettings::drift_gain, {0.0, 1.0}, "",
         "Share of each tick's position residual (estimate minus the linear model's prediction) "
         "the drift d of the prediction takes: offset-free tracking; 0: no drift");
}

Binding make_binding() {
  Binding b;
  b.real("horizon_s", &LmpcSettings::horizon_s, {0.2, 30.0}, "s",
         "Prediction horizon t_h; N = round(horizon_s / period_s) intervals");
  b.reals("state_weights", &LmpcSettings::state_weights, {0.0, 1e6}, "",
          "Q diagonal on z - z_r, z = (x^t, y^t, v cos psi^t, v sin psi^t, x^i, y^i, v cos "
          "psi^i, v sin psi^i)");
  b.real("terminal_weight_factor", &LmpcSettings::terminal_weight_factor, {0.0, 1e6}, "",
         "Terminal weight S = factor * Q");
  b.reals("input_change_weights", &LmpcSettings::input_change_weights, {0.0, 1e6}, "",
          "R diagonal on the change of the virtual inputs u_z between samples; each entry > 0");
  b.real("max_velocity_mps", &LmpcSettings::max_velocity_mps, {0.1, 10.0}, "m/s",
         "Bound on |z3|, |z4|, |z7|, |z8| over the horizon and at its end");
  bind_qp(b);
  bind_transforms(b);
  bind_actuator(
      b, "actuators.tractor_steering",
      [](auto& s) -> auto& { return s.actuators.tractor_steering; }, ".rate_limit_rad_per_s",
      "rad/s", 100.0, "tractor steering");
  bind_actuator(
      b, "actuators.trailer_steering",
      [](auto& s) -> auto& { return s.actuators.trailer_steering; }, ".rate_limit_rad_per_s",
      "rad/s", 100.0, "trailer steering");
  bind_actuator(
      b, "actuators.hydrostat", [](auto& s) -> auto& { return s.actuators.hydrostat; },
      ".rate_limit_pct_per_s", "%/s", 1e4, "hydrostat");
  return b;
}
}  // namespace

const fr::ParameterBinding<LmpcSettings>& lmpc_binding() {
  static const Binding binding = make_binding();
  return binding;
}

fr::ParameterSchema lmpc_schema() {
  return lmpc_binding().schema();
}

std::vector<fr::ParameterIssue> read_lmpc_settings(const fr::ParameterSet& parameters,
                                                   double period_s, LmpcSettings& settings) {
  return lmpc_binding().read_checked(parameters, settings, [period_s](const LmpcSettings& read) {
    return lmpc_settings_issues(read, period_s);
  });
}

std::vector<fr::ParameterIssue> lmpc_settings_issues(const LmpcSettings& s, double period_s) {
  std::vector<fr::ParameterIssue> issues;
  const auto& r = s.input_change_weights;
  if (*std::min_element(r.begin(), r.end()) <= 0.0) {
    issues.push_back(
        {"input_change_weights", "every entry must be > 0 (R must be positive definite)"});
  }
  if (!(period_s > 0.0 && std::isfinite(period_s)) || std::lround(s.horizon_s / period_s) < 1) {
    issues.push_back({"horizon_s", fr::to_toml_text(fr::ParameterValue(s.horizon_s)) +
                                       " s must be at least one control period (run.period_s = " +
                                       fr::to_toml_text(fr::ParameterValue(period_s)) + " s)"});
  }
  return issues;
}

}  // namespace furrow::lmpc
