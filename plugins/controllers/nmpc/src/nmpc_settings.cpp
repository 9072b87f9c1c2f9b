#include "furrow/nmpc/nmpc_settings.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "furrow/ocp/qp_solver_names.hpp"

namespace furrow::nmpc {

namespace {
using Binding = runtime::ParameterBinding<NmpcSettings>;

/// The actuator model of the prediction: lags, rate limits, where each prediction starts.
void bind_actuators(Binding& b) {
  const char* lag_doc =
      "first-order lag of the actuator, a state of the prediction (at least the RK4 step / 2.5)";
  b.real(
      keys::kTractorSteerRate, [](auto& s) -> auto& { return s.actuators[0].rate_limit_per_s; },
      {1e-6, 100.0}, "rad/s",
      "tractor steering rate limit: |d delta_t| <= rate x interval per stage");
  b.real(
      keys::kTractorSteerLag, [](auto& s) -> auto& { return s.actuators[0].time_constant_s; },
      {0.0, 60.0}, "s", lag_doc);
  b.real(
      keys::kTrailerSteerRate, [](auto& s) -> auto& { return s.actuators[1].rate_limit_per_s; },
      {1e-6, 100.0}, "rad/s",
      "trailer steering rate limit: |d delta_i| <= rate x interval per stage");
  b.real(
      keys::kTrailerSteerLag, [](auto& s) -> auto& { return s.actuators[1].time_constant_s; },
      {0.0, 60.0}, "s", lag_doc);
  b.real(
      keys::kHydrostatRate, [](auto& s) -> auto& { return s.actuators[2].rate_limit_per_s; },
      {1e-6, 1e4}, "%/s", "hydrostat rate limit: |d HP| <= rate x interval per stage");
  b.real(
      keys::kHydrostatLag, [](auto& s) -> auto& { return s.actuators[2].time_constant_s; },
      {1e-3, 60.0}, "s", lag_doc);
  b.choice(keys::kActuatorStart, &NmpcSettings::actuator_start,
           {{"observer", ActuatorStart::observer},
            {"measurement", ActuatorStart::measurement},
            {"command", ActuatorStart::command}},
           "the actuator positions each prediction starts from: the lag and rate model run from "
           "the last command and corrected by the measured positions (observer), the measured "
           "positions (measurement), or the last command (command)");
  b.real(keys::kActuatorGain, &NmpcSettings::actuator_measurement_gain, {0.0, 1.0}, "",
         "observer: share of (measured - predicted) position taken per tick");
}

/// eq. (9)'s weights, the model of the trailer and the input bounds.
void bind_problem(Binding& b) {
  b.reals(keys::kStateWeight, &NmpcSettings::state_weight, {.minimum = 0.0}, "",
          "Q: diagonal weight of (xt, yt, psit, xi, yi, psii, v) minus the reference at every "
          "node (paper eq. 9)");
  b.reals(keys::kTerminalWeight, &NmpcSettings::terminal_weight, {.minimum = 0.0}, "",
          "S: diagonal weight of the terminal state error (paper: 10 Q)");
  b.reals(keys::kInputRateWeight, &NmpcSettings::input_rate_weight, {.minimum = 0.0}, "",
          "R: diagonal weight of the input change (d delta_t rad, d delta_i rad, d HP %) per "
          "interval");
  b.reals(keys::kInputWeight, &NmpcSettings::input_weight, {.minimum = 0.0}, "",
          "diagonal weight of (delta_t rad, delta_i rad, HP - v_ref / K %) at every node; not "
          "part of eq. (9), for the trailer steering that eq. (1) cannot see drift "
          "(docs/nmpc.md)");
  b.choice(keys::kArticulation, &NmpcSettings::articulation,
           {{"link_yaw", ocp::ArticulationSource::link_yaw},
            {"state", ocp::ArticulationSource::state},
            {"parameter", ocp::ArticulationSource::parameter}},
           "the trailer in the prediction: the hitch link's yaw as its yaw state, beta = psi_t - "
           "psi_link, the wheel heading psi_link - delta_i (link_yaw: delta_i steers the "
           "trailer); beta = psi_t - psi_i - delta_i at every node (state: delta_i drops out at "
           "eta = 1); or the estimate held as in eq. (1) (parameter; makes delta_i chase beta), "
           "docs/nmpc.md");
  b.choice(keys::kTrailerStart, &NmpcSettings::trailer_from_hitch,
           {{"hitch", true}, {"estimate", false}},
           "the trailer position each prediction starts from: placed by the hitch geometry from "
           "the estimated tractor pose, beta and the trailer steering (hitch), or the estimate's "
           "own (estimate)");
  b.real(keys::kTractorSteerMax, &NmpcSettings::tractor_steer_max_rad, {0.0, 1.5}, "rad",
         "|delta_t| bound (paper: 35 deg)");
  b.real(keys::kTrailerSteerMax, &NmpcSettings::trailer_steer_max_rad, {0.0, 1.5}, "rad",
         "|delta_i| bound (paper: 25 deg)");
  b.real(keys::kHydrostatMin, &NmpcSettings::hydrostat_min_pct, {-100.0, 100.0}, "%",
         "lower bound of the hydrostat position");
  b.real(keys::kHydrostatMax, &NmpcSettings::hydrostat_max_pct, {-100.0, 100.0}, "%",
         "upper bound of the hydrostat position");
}

/// The real-time iteration's QP and the QP record.
void bind_qp(Binding& b) {
  b.text(keys::kQpSolver, &NmpcSettings::qp_solver, ocp::qp_solver_names(),
         "QP backend of the RTI");
  b.integer(keys::kQpMaxIterations, &NmpcSettings::qp_max_iterations, {1.0, 1000.0},
            "QP iteration limit per tick");
  b.real(keys::kQpTolerance, &NmpcSettings::qp_tolerance, {1e-14, 1.0}, "",
         "QP KKT residual tolerance (max-norm)");
  b.real(keys::kQpMaxTime, &NmpcSettings::qp_max_time_us, {0.0, 1e7}, "us",
         "wall-time budget of each tick's QP (0: none): once spent and the QP's iterate meets its "
         "dynamics and bounds, that iterate is used (a degraded tick, status max_time_reached)");
  b.boolean(keys::kQpWarmStart, &NmpcSettings::qp_warm_start,
            "start each QP from the previous QP's multipliers, shifted one interval with the "
            "guess, and a zero step (false: centred multipliers every tick, a cold interior "
            "point start)");
  b.text(keys::kQpRecordFile, &NmpcSettings::qp_record_file, {},
         "record the ticks' QPs and their solutions to this QP sequence file (relative to the "
         "working directory; written when the run ends; empty: off; solver = rti only)");
  b.integer(keys::kQpRecordEvery, &NmpcSettings::qp_record_every, {1.0, 1000000.0},
            "record the 1st, (n + 1)-th, ... QP");
  b.integer(keys::kQpRecordMax, &NmpcSettings::qp_record_max, {1.0, 100000.0},
            "QPs recorded at most (their memory is allocated at configure)");
}

Binding make_binding() {
  Binding b;
  bind_problem(b);
  bind_actuators(b);
  b.real(keys::kHorizon, &NmpcSettings::horizon_s, {0.01, 60.0}, "s", "prediction horizon t_h");
  b.integer(keys::kIntervals, &NmpcSettings::intervals, {1.0, 200.0},
            "shooting intervals N over the horizon");
  b.integer(keys::kIntegratorSteps, &NmpcSettings::integrator_steps, {1.0, 50.0},
            "RK4 steps per shooting interval");
  b.choice(keys::kSolver, &NmpcSettings::solver,
           {{"rti", NlpSolver::rti}, {"ipopt", NlpSolver::ipopt}},
           "one Gauss-Newton QP per tick (rti), or the NLP solved to convergence by Ipopt "
           "(allocates; for comparison)");
  bind_qp(b);
  b.integer(keys::kIpoptMaxIterations, &NmpcSettings::ipopt_max_iterations, {1.0, 100000.0},
            "Ipopt iteration limit per tick");
  b.real(keys::kIpoptTolerance, &NmpcSettings::ipopt_tolerance, {1e-14, 1.0}, "", "Ipopt tol");
  b.real(keys::kRecoveryJumpRatio, &NmpcSettings::recovery_jump_ratio, {.minimum = 0.0}, "",
         "re-initialise by a rollout from the estimate when it jumps by more than this fraction "
         "of (predicted path length + recovery.scale_m)");
  b.real(keys::kRecoveryScale, &NmpcSettings::recovery_scale_m, {.minimum = 0.0}, "m",
         "length added to the predicted path length in the jump test");
  b.real(keys::kRecoveryYawJump, &NmpcSettings::recovery_yaw_jump_rad, {.minimum = 0.0}, "rad",
         "re-initialise when a yaw estimate jumps by more than this");
  return b;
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

}  // namespace

const runtime::ParameterBinding<NmpcSettings>& nmpc_binding() {
  static const Binding binding = make_binding();
  return binding;
}

runtime::ParameterSchema nmpc_parameter_schema() {
  return nmpc_binding().schema();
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

std::vector<runtime::ParameterIssue> read_settings_issues(const runtime::ParameterSet& parameters,
                                                          double period_s, NmpcSettings& settings) {
  return nmpc_binding().read_checked(parameters, settings, [period_s](const NmpcSettings& read) {
    return settings_issues(read, period_s);
  });
}

runtime::Status read_settings(const runtime::ParameterSet& parameters, double period_s,
                              NmpcSettings& settings) {
  return runtime::issues_status("nmpc", read_settings_issues(parameters, period_s, settings));
}

}  // namespace furrow::nmpc
