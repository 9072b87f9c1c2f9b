#include "furrow/nmpc/nmpc_settings.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace furrow::nmpc {

namespace {
using runtime::ParameterSpec;
using runtime::ParameterType;

template <std::size_t n>
std::vector<double> as_vector(const std::array<double, n>& values) {
  return std::vector<double>(values.begin(), values.end());
}

template <std::size_t n>
void copy_array(const std::vector<double>& from, std::array<double, n>& to) {
  for (std::size_t i = 0; i < n; ++i) to[i] = from.at(i);
}

ParameterSpec real_spec(const char* key, double value, std::optional<double> minimum,
                        std::optional<double> maximum, const char* unit, const char* doc) {
  return ParameterSpec{.key = key,
                       .type = ParameterType::real,
                       .default_value = value,
                       .minimum = minimum,
                       .maximum = maximum,
                       .unit = unit,
                       .doc = doc};
}

ParameterSpec integer_spec(const char* key, int value, double minimum, double maximum,
                           const char* doc) {
  return ParameterSpec{.key = key,
                       .type = ParameterType::integer,
                       .default_value = std::int64_t{value},
                       .minimum = minimum,
                       .maximum = maximum,
                       .doc = doc};
}

ParameterSpec weights_spec(const char* key, std::vector<double> value, const char* doc) {
  const std::size_t size = value.size();
  return ParameterSpec{.key = key,
                       .type = ParameterType::real_array,
                       .default_value = std::move(value),
                       .minimum = 0.0,
                       .array_size = size,
                       .doc = doc};
}
void add_actuator_specs(runtime::ParameterSchema& schema, const NmpcSettings& d) {
  const char* lag_doc =
      "first-order lag of the actuator, a state of the prediction (at least the RK4 step / 2.5)";
  schema.add(real_spec(keys::kTractorSteerRate, d.actuators[0].rate_limit_per_s, 1e-6, 100.0,
                       "rad/s",
                       "tractor steering rate limit: |d delta_t| <= rate x interval per stage"));
  schema.add(
      real_spec(keys::kTractorSteerLag, d.actuators[0].time_constant_s, 0.0, 60.0, "s", lag_doc));
  schema.add(real_spec(keys::kTrailerSteerRate, d.actuators[1].rate_limit_per_s, 1e-6, 100.0,
                       "rad/s",
                       "trailer steering rate limit: |d delta_i| <= rate x interval per stage"));
  schema.add(
      real_spec(keys::kTrailerSteerLag, d.actuators[1].time_constant_s, 0.0, 60.0, "s", lag_doc));
  schema.add(real_spec(keys::kHydrostatRate, d.actuators[2].rate_limit_per_s, 1e-6, 1e4, "%/s",
                       "hydrostat rate limit: |d HP| <= rate x interval per stage"));
  schema.add(
      real_spec(keys::kHydrostatLag, d.actuators[2].time_constant_s, 1e-3, 60.0, "s", lag_doc));
  schema.add(ParameterSpec{.key = keys::kActuatorStart,
                           .type = ParameterType::string,
                           .default_value = std::string("observer"),
                           .choices = {"observer", "measurement", "command"},
                           .doc = "the actuator positions each prediction starts from: the lag "
                                  "and rate model run from the last command and corrected by "
                                  "the measured positions (observer), the measured positions "
                                  "(measurement), or the last command (command)"});
  schema.add(real_spec(keys::kActuatorGain, d.actuator_measurement_gain, 0.0, 1.0, "",
                       "observer: share of (measured - predicted) position taken per tick"));
}

void read_actuators(const runtime::ParameterSet& parameters, NmpcSettings& s) {
  s.actuators[0] = {parameters.real(keys::kTractorSteerLag),
                    parameters.real(keys::kTractorSteerRate)};
  s.actuators[1] = {parameters.real(keys::kTrailerSteerLag),
                    parameters.real(keys::kTrailerSteerRate)};
  s.actuators[2] = {parameters.real(keys::kHydrostatLag), parameters.real(keys::kHydrostatRate)};
  const std::string start = parameters.string(keys::kActuatorStart);
  s.actuator_start = start == "measurement" ? ActuatorStart::measurement
                     : start == "command"   ? ActuatorStart::command
                                            : ActuatorStart::observer;
  s.actuator_measurement_gain = parameters.real(keys::kActuatorGain);
}

std::string number(double value) {
  return runtime::to_toml_text(runtime::ParameterValue(value));
}

/// RK4 on a' = (c - a) / T is stable for steps below 2.78 T; 2.5 T leaves a margin.
void check_lags_integrable(const NmpcSettings& s, std::vector<runtime::ParameterIssue>& issues) {
  const double step_s = s.interval_s() / s.integrator_steps;
  const char* names[] = {keys::kTractorSteerLag, keys::kTrailerSteerLag, keys::kHydrostatLag};
  for (int i = 0; i < 3; ++i) {
    if (s.actuators[i].time_constant_s * 2.5 < step_s) {
      issues.push_back({names[i], number(s.actuators[i].time_constant_s) +
                                      " s is below the RK4 step / 2.5 = " + number(step_s / 2.5) +
                                      " s: raise integrator_steps"});
    }
  }
}

/// The warm start shifts the guess by whole shooting intervals per control period.
void check_period_multiple(const NmpcSettings& s, double period_s,
                           std::vector<runtime::ParameterIssue>& issues) {
  const double ratio = period_s / s.interval_s();
  if (period_s > 0.0 && std::round(ratio) >= 1.0 &&
      std::abs(ratio - std::round(ratio)) <= 1e-9 * std::max(1.0, ratio)) {
    return;
  }
  issues.push_back({keys::kHorizon, "the control period run.period_s = " + number(period_s) +
                                        " s must be a whole multiple of horizon_s / intervals = " +
                                        number(s.horizon_s) + " / " + std::to_string(s.intervals) +
                                        " = " + number(s.interval_s()) + " s"});
}

void add_qp_record_specs(runtime::ParameterSchema& schema, const NmpcSettings& d) {
  schema.add(ParameterSpec{.key = keys::kQpRecordFile,
                           .type = ParameterType::string,
                           .default_value = d.qp_record_file,
                           .doc = "record the ticks' QPs and their solutions to this QP "
                                  "sequence file (relative to the working directory; written "
                                  "when the run ends; empty: off; solver = rti only)"});
  schema.add(integer_spec(keys::kQpRecordEvery, d.qp_record_every, 1, 1000000,
                          "record the 1st, (n + 1)-th, ... QP"));
  schema.add(integer_spec(keys::kQpRecordMax, d.qp_record_max, 1, 100000,
                          "QPs recorded at most (their memory is allocated at configure)"));
}

void read_qp_record(const runtime::ParameterSet& parameters, NmpcSettings& s) {
  s.qp_record_file = parameters.string(keys::kQpRecordFile);
  s.qp_record_every = static_cast<int>(parameters.integer(keys::kQpRecordEvery));
  s.qp_record_max = static_cast<int>(parameters.integer(keys::kQpRecordMax));
}

ocp::ArticulationSource articulation_from(const std::string& name) {
  if (name == "parameter") return ocp::ArticulationSource::parameter;
  if (name == "state") return ocp::ArticulationSource::state;
  return ocp::ArticulationSource::link_yaw;
}
}  // namespace

runtime::ParameterSchema nmpc_parameter_schema() {
  const NmpcSettings d;
  runtime::ParameterSchema schema;
  schema.add(weights_spec(keys::kStateWeight, as_vector(d.state_weight),
                          "Q: diagonal weight of (xt, yt, psit, xi, yi, psii, v) minus the "
                          "reference at every node (paper eq. 9)"));
  schema.add(weights_spec(keys::kTerminalWeight, as_vector(d.terminal_weight),
                          "S: diagonal weight of the terminal state error (paper: 10 Q)"));
  schema.add(weights_spec(keys::kInputRateWeight, as_vector(d.input_rate_weight),
                          "R: diagonal weight of the input change (d delta_t rad, d delta_i rad, "
                          "d HP %) per interval"));
  schema.add(weights_spec(keys::kInputWeight, as_vector(d.input_weight),
                          "diagonal weight of (delta_t rad, delta_i rad, HP - v_ref / K %) at "
                          "every node; not part of eq. (9), for the trailer steering that eq. (1) "
                          "cannot see drift (docs/nmpc.md)"));
  schema.add(ParameterSpec{.key = keys::kArticulation,
                           .type = ParameterType::string,
                           .default_value = std::string("link_yaw"),
                           .choices = {"link_yaw", "state", "parameter"},
                           .doc = "the trailer in the prediction: the hitch link's yaw as its "
                                  "yaw state, beta = psi_t - psi_link, the wheel heading "
                                  "psi_link - delta_i (link_yaw: delta_i steers the trailer); "
                                  "beta = psi_t - psi_i - delta_i at every node (state: delta_i "
                                  "drops out at eta = 1); or the estimate held as in eq. (1) "
                                  "(parameter; makes delta_i chase beta), docs/nmpc.md"});
  schema.add(ParameterSpec{.key = keys::kTrailerStart,
                           .type = ParameterType::string,
                           .default_value = std::string("hitch"),
                           .choices = {"hitch", "estimate"},
                           .doc =
                               "the trailer position each prediction starts from: placed by "
                               "the hitch geometry from the estimated tractor pose, beta and "
                               "the trailer steering (hitch), or the estimate's own (estimate)"});
  schema.add(real_spec(keys::kTractorSteerMax, d.tractor_steer_max_rad, 0.0, 1.5, "rad",
                       "|delta_t| bound (paper: 35 deg)"));
  schema.add(real_spec(keys::kTrailerSteerMax, d.trailer_steer_max_rad, 0.0, 1.5, "rad",
                       "|delta_i| bound (paper: 25 deg)"));
  schema.add(real_spec(keys::kHydrostatMin, d.hydrostat_min_pct, -100.0, 100.0, "%",
                       "lower bound of the hydrostat position"));
  schema.add(real_spec(keys::kHydrostatMax, d.hydrostat_max_pct, -100.0, 100.0, "%",
                       "upper bound of the hydrostat position"));
  add_actuator_specs(schema, d);
  schema.add(real_spec(keys::kHorizon, d.horizon_s, 0.01, 60.0, "s", "prediction horizon t_h"));
  schema.add(
      integer_spec(keys::kIntervals, d.intervals, 1, 200, "shooting intervals N over the horizon"));
  schema.add(integer_spec(keys::kIntegratorSteps, d.integrator_steps, 1, 50,
                          "RK4 steps per shooting interval"));
  schema.add(ParameterSpec{.key = keys::kSolver,
                           .type = ParameterType::string,
                           .default_value = std::string("rti"),
                           .choices = {"rti", "ipopt"},
                           .doc = "one Gauss-Newton QP per tick (rti), or the NLP solved to "
                                  "convergence by Ipopt (allocates; for comparison)"});
  schema.add(ParameterSpec{.key = keys::kQpSolver,
                           .type = ParameterType::string,
                           .default_value = d.qp_solver,
                           .choices = {"riccati_ipm", "sparse_ipm"},
                           .doc = "QP backend of the RTI"});
  schema.add(integer_spec(keys::kQpMaxIterations, d.qp_max_iterations, 1, 1000,
                          "QP iteration limit per tick"));
  schema.add(real_spec(keys::kQpTolerance, d.qp_tolerance, 1e-14, 1.0, "",
                       "QP KKT residual tolerance (max-norm)"));
  schema.add(real_spec(keys::kQpMaxTime, d.qp_max_time_us, 0.0, 1e7, "us",
                       "wall-time budget of each tick's QP (0: none): when spent, the QP's "
                       "iterate is used if its dynamics and bounds are met (a degraded tick, "
                       "status max_time_reached), otherwise the tick fails"));
  schema.add(ParameterSpec{.key = keys::kQpWarmStart,
                           .type = ParameterType::boolean,
                           .default_value = d.qp_warm_start,
                           .doc = "start each QP from the previous QP's multipliers, shifted "
                                  "one interval with the guess, and a zero step (false: centred "
                                  "multipliers every tick, a cold interior point start)"});
  add_qp_record_specs(schema, d);
  schema.add(integer_spec(keys::kIpoptMaxIterations, d.ipopt_max_iterations, 1, 100000,
                          "Ipopt iteration limit per tick"));
  schema.add(real_spec(keys::kIpoptTolerance, d.ipopt_tolerance, 1e-14, 1.0, "", "Ipopt tol"));
  schema.add(real_spec(keys::kRecoveryJumpRatio, d.recovery_jump_ratio, 0.0, std::nullopt, "",
                       "re-initialise by a rollout from the estimate when it jumps by more than "
                       "this fraction of (predicted path length + recovery.scale_m)"));
  schema.add(real_spec(keys::kRecoveryScale, d.recovery_scale_m, 0.0, std::nullopt, "m",
                       "length added to the predicted path length in the jump test"));
  schema.add(real_spec(keys::kRecoveryYawJump, d.recovery_yaw_jump_rad, 0.0, std::nullopt, "rad",
                       "re-initialise when a yaw estimate jumps by more than this"));
  return schema;
}

std::vector<runtime::ParameterIssue> settings_issues(const NmpcSettings& s, double period_s) {
  std::vector<runtime::ParameterIssue> issues;
  for (double w : s.input_rate_weight) {
    if (!(w > 0.0)) {
      issues.push_back({keys::kInputRateWeight, "must be > 0 in every entry (the QP needs R > 0)"});
      break;
    }
  }
  if (!(s.hydrostat_min_pct < s.hydrostat_max_pct)) {
    issues.push_back({keys::kHydrostatMin, number(s.hydrostat_min_pct) + " must be below " +
                                               keys::kHydrostatMax + " = " +
                                               number(s.hydrostat_max_pct)});
  }
  if (!(s.intervals >= 1) || !(s.horizon_s > 0.0)) {
    issues.push_back({keys::kHorizon, "horizon_s and intervals must be positive"});
    return issues;
  }
  check_period_multiple(s, period_s, issues);
  check_lags_integrable(s, issues);
  if (!s.qp_record_file.empty() && s.solver != NlpSolver::rti) {
    issues.push_back({keys::kQpRecordFile, "needs solver = \"rti\" (Ipopt solves no QPs)"});
  }
  // The file is written when the run ends: a missing directory must not wait until then.
  const std::filesystem::path record_directory =
      std::filesystem::path(s.qp_record_file).parent_path();
  std::error_code error;
  if (!s.qp_record_file.empty() && !record_directory.empty() &&
      !std::filesystem::is_directory(record_directory, error)) {
    issues.push_back({keys::kQpRecordFile, "directory '" + record_directory.string() +
                                               "' does not exist (the file is written when the "
                                               "run ends)"});
  }
  return issues;
}

NmpcSettings settings_from(const runtime::ParameterSet& parameters) {
  NmpcSettings s;
  copy_array(parameters.reals(keys::kStateWeight), s.state_weight);
  copy_array(parameters.reals(keys::kTerminalWeight), s.terminal_weight);
  copy_array(parameters.reals(keys::kInputRateWeight), s.input_rate_weight);
  copy_array(parameters.reals(keys::kInputWeight), s.input_weight);
  s.articulation = articulation_from(parameters.string(keys::kArticulation));
  read_actuators(parameters, s);
  s.trailer_from_hitch = parameters.string(keys::kTrailerStart) == "hitch";
  s.tractor_steer_max_rad = parameters.real(keys::kTractorSteerMax);
  s.trailer_steer_max_rad = parameters.real(keys::kTrailerSteerMax);
  s.hydrostat_min_pct = parameters.real(keys::kHydrostatMin);
  s.hydrostat_max_pct = parameters.real(keys::kHydrostatMax);
  s.horizon_s = parameters.real(keys::kHorizon);
  s.intervals = static_cast<int>(parameters.integer(keys::kIntervals));
  s.integrator_steps = static_cast<int>(parameters.integer(keys::kIntegratorSteps));
  s.solver = parameters.string(keys::kSolver) == "ipopt" ? NlpSolver::ipopt : NlpSolver::rti;
  s.qp_solver = parameters.string(keys::kQpSolver);
  s.qp_max_iterations = static_cast<int>(parameters.integer(keys::kQpMaxIterations));
  s.qp_tolerance = parameters.real(keys::kQpTolerance);
  s.qp_max_time_us = parameters.real(keys::kQpMaxTime);
  s.qp_warm_start = parameters.boolean(keys::kQpWarmStart);
  read_qp_record(parameters, s);
  s.ipopt_max_iterations = static_cast<int>(parameters.integer(keys::kIpoptMaxIterations));
  s.ipopt_tolerance = parameters.real(keys::kIpoptTolerance);
  s.recovery_jump_ratio = parameters.real(keys::kRecoveryJumpRatio);
  s.recovery_scale_m = parameters.real(keys::kRecoveryScale);
  s.recovery_yaw_jump_rad = parameters.real(keys::kRecoveryYawJump);
  return s;
}

runtime::Status read_settings(const runtime::ParameterSet& parameters, double period_s,
                              NmpcSettings& settings) {
  try {
    NmpcSettings s = settings_from(parameters);
    const runtime::Status checked = runtime::issues_status("nmpc", settings_issues(s, period_s));
    if (!checked) return checked;
    settings = s;
    return runtime::Status::ok();
  } catch (const std::exception& error) {
    return runtime::Status::error(std::string("nmpc: ") + error.what());
  }
}

}  // namespace furrow::nmpc
