#include "furrow/lmpc/lmpc_settings.hpp"

#include <algorithm>
#include <cmath>

namespace furrow::lmpc {

namespace fr = furrow::runtime;

namespace {
fr::ParameterSpec real_spec(std::string key, double value, double minimum, double maximum,
                            std::string unit, std::string doc) {
  return {.key = std::move(key),
          .type = fr::ParameterType::real,
          .default_value = value,
          .minimum = minimum,
          .maximum = maximum,
          .unit = std::move(unit),
          .doc = std::move(doc)};
}

template <std::size_t N>
fr::ParameterSpec weights_spec(std::string key, const std::array<double, N>& value,
                               std::string doc) {
  return {.key = std::move(key),
          .type = fr::ParameterType::real_array,
          .default_value = std::vector<double>(value.begin(), value.end()),
          .minimum = 0.0,
          .maximum = 1e6,
          .array_size = N,
          .doc = std::move(doc)};
}
void add_actuator_specs(fr::ParameterSchema& schema, const std::string& prefix,
                        const ActuatorModel& d, const std::string& rate_unit, double max_rate,
                        const std::string& what) {
  schema
      .add(real_spec(prefix + ".time_constant_s", d.time_constant_s, 0.0, 10.0, "s",
                     "Lag of the " + what + " in the prediction (a state of the QP); 0: none"))
      .add(real_spec(prefix + ".rate_limit_" + rate_unit, d.rate_limit, 1e-3, max_rate,
                     rate_unit == "pct_per_s" ? "%/s" : "rad/s",
                     "Fastest the " + what + " moves: no command moves further per period"));
}

ActuatorModel read_actuator(const fr::ParameterSet& parameters, const std::string& prefix,
                            const std::string& rate_unit) {
  return {parameters.real(prefix + ".time_constant_s"),
          parameters.real(prefix + ".rate_limit_" + rate_unit)};
}
}  // namespace

fr::ParameterSchema lmpc_schema() {
  const LmpcSettings d;
  fr::ParameterSchema schema;
  schema
      .add(real_spec("horizon_s", d.horizon_s, 0.2, 30.0, "s",
                     "Prediction horizon t_h; N = round(horizon_s / period_s) intervals"))
      .add(weights_spec("state_weights", d.state_weights,
                        "Q diagonal on z - z_r, z = (x^t, y^t, v cos psi^t, v sin psi^t, x^i, "
                        "y^i, v cos psi^i, v sin psi^i)"))
      .add(real_spec("terminal_weight_factor", d.terminal_weight_factor, 0.0, 1e6, "",
                     "Terminal weight S = factor * Q"))
      .add(weights_spec("input_change_weights", d.input_change_weights,
                        "R diagonal on the change of the virtual inputs u_z between samples; "
                        "each entry > 0"))
      .add(real_spec("max_velocity_mps", d.max_velocity_mps, 0.1, 10.0, "m/s",
                     "Bound on |z3|, |z4|, |z7|, |z8| over the horizon and at its end"))
      .add({.key = "qp_solver",
            .type = fr::ParameterType::string,
            .default_value = d.qp_solver,
            .choices = {"condensed_active_set", "riccati_ipm", "sparse_ipm"},
            .doc = "QP backend of core/ocp: the condensed QP by the dual active-set method, or "
                   "the banded QP by an interior point method"})
      .add({.key = "unconstrained_first",
            .type = fr::ParameterType::boolean,
            .default_value = d.unconstrained_first,
            .doc = "Interior point backends: use the precomputed unconstrained optimum when it "
                   "keeps every speed bound (then it is the QP's exact solution); else run "
                   "qp_solver"})
      .add({.key = "warm_start",
            .type = fr::ParameterType::boolean,
            .default_value = d.warm_start,
            .doc = "condensed_active_set: start from the previous tick's active set shifted by "
                   "one stage (false: from the unconstrained optimum)"})
      .add({.key = "qp_max_iterations",
            .type = fr::ParameterType::integer,
            .default_value = std::int64_t{d.qp_max_iterations},
            .minimum = 1.0,
            .maximum = 1000.0,
            .doc = "Iteration limit per tick (interior point iterations, or active-set adds "
                   "plus drops)"})
      .add(real_spec("qp_tolerance", d.qp_tolerance, 1e-14, 1e-2, "",
                     "KKT residual (max-norm) at which the QP counts as converged"))
      .add(real_spec("min_steering_speed_mps", d.min_steering_speed_mps, 1e-3, 2.0, "m/s",
                     "Below this ground speed the steering angles hold their previous values "
                     "(the transform divides by v^2); HP still follows the linear design"))
      .add({.key = "use_traction_estimates",
            .type = fr::ParameterType::boolean,
            .default_value = d.use_traction_estimates,
            .doc = "Use mu, kappa, eta in the transforms when the estimator learns them "
                   "(false: 1, the paper's version)"})
      .add({.key = "trailer_pose",
            .type = fr::ParameterType::string,
            .default_value = std::string("hitch_geometry"),
            .choices = {"hitch_geometry", "estimate"},
            .doc = "Trailer pose for z5..z8: from the tractor pose, beta and the last delta^i, "
                   "or the estimator's x^i, y^i, psi^i"})
      .add({.key = "trailer_steering",
            .type = fr::ParameterType::string,
            .default_value = std::string("wheel_heading"),
            .choices = {"wheel_heading", "yaw_rate"},
            .doc = "delta^i from the trailer's virtual input: turn the wheel's heading at the "
                   "wanted rate (psi^i' = psi^L' - delta^i'), or the paper's inverse of eq. (1)'s "
                   "yaw rate (drives a towed trailer's steering to its stop)"})
      .add(real_spec("actuators.measurement_gain", d.actuators.measurement_gain, 0.0, 1.0, "",
                     "Weight of the measured actuator positions against the lag model's "
                     "prediction (1: the measurement as is)"))
      .add(real_spec("start_hold_distance_m", d.start_hold_distance_m, 0.0, 100.0, "m",
                     "Steering held straight from the standing start until the vehicle has "
                     "driven this far (the heading is unobservable at rest); 0: off"))
      .add(real_spec("steering_weight_speed_mps", d.steering_weight_speed_mps, 0.0, 10.0, "m/s",
                     "Ground speed at which input_change_weights[1] (across the tractor) holds; at "
                     "speed w it is scaled by (this / w)^4, the same weight on a change of "
                     "steering angle at every speed; 0: not scheduled"))
      .add(real_spec("drift_gain", d.drift_gain, 0.0, 1.0, "",
                     "Share of each tick's position residual (estimate minus the linear model's "
                     "prediction) the drift d of the prediction takes: offset-free tracking; "
                     "0: no drift"));
  add_actuator_specs(schema, "actuators.tractor_steering", d.actuators.tractor_steering,
                     "rad_per_s", 100.0, "tractor steering");
  add_actuator_specs(schema, "actuators.trailer_steering", d.actuators.trailer_steering,
                     "rad_per_s", 100.0, "trailer steering");
  add_actuator_specs(schema, "actuators.hydrostat", d.actuators.hydrostat, "pct_per_s", 1e4,
                     "hydrostat");
  return schema;
}

fr::Status read_lmpc_settings(const fr::ParameterSet& parameters, LmpcSettings& s) {
  s.horizon_s = parameters.real("horizon_s");
  const auto& q = parameters.reals("state_weights");
  const auto& r = parameters.reals("input_change_weights");
  if (q.size() != s.state_weights.size() || r.size() != s.input_change_weights.size()) {
    return fr::Status::error("state_weights needs 8 entries and input_change_weights 4");
  }
  std::copy(q.begin(), q.end(), s.state_weights.begin());
  std::copy(r.begin(), r.end(), s.input_change_weights.begin());
  s.terminal_weight_factor = parameters.real("terminal_weight_factor");
  s.max_velocity_mps = parameters.real("max_velocity_mps");
  s.qp_solver = parameters.string("qp_solver");
  s.unconstrained_first = parameters.boolean("unconstrained_first");
  s.warm_start = parameters.boolean("warm_start");
  s.qp_max_iterations = static_cast<int>(parameters.integer("qp_max_iterations"));
  s.qp_tolerance = parameters.real("qp_tolerance");
  s.min_steering_speed_mps = parameters.real("min_steering_speed_mps");
  s.use_traction_estimates = parameters.boolean("use_traction_estimates");
  s.trailer_pose = parameters.string("trailer_pose") == "estimate" ? TrailerPose::estimate
                                                                   : TrailerPose::hitch_geometry;
  s.trailer_steering = parameters.string("trailer_steering") == "yaw_rate"
                           ? TrailerSteering::yaw_rate
                           : TrailerSteering::wheel_heading;
  s.actuators.tractor_steering =
      read_actuator(parameters, "actuators.tractor_steering", "rad_per_s");
  s.actuators.trailer_steering =
      read_actuator(parameters, "actuators.trailer_steering", "rad_per_s");
  s.actuators.hydrostat = read_actuator(parameters, "actuators.hydrostat", "pct_per_s");
  s.actuators.measurement_gain = parameters.real("actuators.measurement_gain");
  s.start_hold_distance_m = parameters.real("start_hold_distance_m");
  s.steering_weight_speed_mps = parameters.real("steering_weight_speed_mps");
  s.drift_gain = parameters.real("drift_gain");
  return fr::Status::ok();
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
