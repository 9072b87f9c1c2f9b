#include "furrow/nmhe/nmhe_parameters.hpp"

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "furrow/estimators/parameter_helpers.hpp"

namespace furrow::nmhe {

using estimators::boolean_or;
using estimators::integer_or;
using estimators::kMinSigma;
using estimators::real_or;
using estimators::real_spec;
using estimators::sigma_spec;
using estimators::string_or;

runtime::ParameterSchema nmhe_parameter_schema() {
  const NmheOptions d;
  runtime::ParameterSchema schema;
  schema.add(real_spec(keys::kHorizon, d.horizon_s, 1e-3, 1000.0, "s",
                       "estimation window t_h; a whole number of control periods (paper: 3 s)"));
  schema.add({.key = keys::kRk4Steps,
              .type = runtime::ParameterType::integer,
              .default_value = std::int64_t{d.rk4_steps},
              .minimum = 1.0,
              .maximum = static_cast<double>(kMaxRk4Steps),
              .doc = "RK4 steps per shooting interval"});
  schema.add({.key = keys::kQpSolver,
              .type = runtime::ParameterType::string,
              .default_value = d.qp_solver,
              .choices = {"riccati_ipm", "sparse_ipm"},
              .doc = "QP backend of the real-time iteration"});
  schema.add({.key = keys::kQpMaxIterations,
              .type = runtime::ParameterType::integer,
              .default_value = std::int64_t{d.qp_max_iterations},
              .minimum = 1.0,
              .maximum = 1000.0,
              .doc = "interior-point iteration limit of the one QP per sample"});
  schema.add(real_spec(keys::kQpTolerance, d.qp_tolerance, 1e-14, 1.0, "",
                       "KKT residual at which the QP counts as converged"));
  schema.add({.key = keys::kQpPreparedRecursion,
              .type = runtime::ParameterType::boolean,
              .default_value = d.qp_prepared_recursion,
              .doc = "solve each QP by the filter recursion prepared before the measurement "
                     "(the backend only when a bound before the newest node is active)"});
  schema.add(sigma_spec(keys::kSigmaPosition, d.sigma_position_m, kMinSigma, "m",
                        "standard deviation of each GNSS coordinate (paper: 0.03 m)"));
  schema.add(sigma_spec(keys::kSigmaSpeed, d.sigma_speed_mps, kMinSigma, "m/s",
                        "standard deviation of the wheel speed (paper: 0.1 m/s)"));
  schema.add(sigma_spec(keys::kSigmaTractorSteering, d.sigma_tractor_steering_rad, kMinSigma, "rad",
                        "standard deviation of delta^t (paper: 0.0175 rad)"));
  schema.add(sigma_spec(keys::kSigmaTrailerSteering, d.sigma_trailer_steering_rad, kMinSigma, "rad",
                        "standard deviation of delta^i (paper: 0.0175 rad)"));
  schema.add(sigma_spec(keys::kSigmaHydrostat, d.sigma_hydrostat_pct, kMinSigma, "%",
                        "standard deviation of HP (paper: 3 %)"));
  schema.add(sigma_spec(keys::kSigmaDrawbar, d.sigma_drawbar_rad, kMinSigma, "rad",
                        "standard deviation of beta (paper: 0.0175 rad)"));
  schema.add({.key = keys::kDUpdate,
              .type = runtime::ParameterType::real_array,
              .default_value = std::vector<double>(d.d_update.begin(), d.d_update.end()),
              .minimum = 1e-12,
              .array_size = kDUpdateSize,
              .doc = "arrival-cost update weight D_update (inverse process-noise variance per "
                     "period) in the paper's order x^t y^t psi^t x^i y^i psi^i mu kappa eta "
                     "beta v"});
  schema.add({.key = keys::kHoldUnexcited,
              .type = runtime::ParameterType::boolean,
              .default_value = d.hold_unexcited,
              .doc = "forget (add D_update to the arrival covariance) only what the leaving data "
                     "excites; otherwise add d_hold (false: always D_update, the paper)"});
  schema.add({.key = keys::kDHold,
              .type = runtime::ParameterType::real_array,
              .default_value = std::vector<double>(d.d_hold.begin(), d.d_hold.end()),
              .minimum = 1e-12,
              .array_size = kDUpdateSize,
              .doc = "process-noise variance per period of an unexcited state, paper order as "
                     "d_update (taken as min(d_hold, d_update))"});
  schema.add(real_spec(keys::kExcitationSpeed, d.excitation_speed_mps, 1e-3, 100.0, "m/s",
                       "ground speed from which the track excites heading and mu fully"));
  schema.add(real_spec(keys::kExcitationYawRate, d.excitation_yaw_rate_rad_per_s, 1e-4, 10.0,
                       "rad/s",
                       "yaw rate per unit kappa (eta) from which the steering excites it fully"));
  schema.add(real_spec(keys::kHoldMemory, d.hold_memory_s, 0.01, 1000.0, "s",
                       "time constant of the excitation-weighted mean of each traction "
                       "parameter at which it is held when its excitation falls"));
  schema.add(real_spec(keys::kRelearnVariance, d.relearn_variance, 0.0, 1.0, "",
                       "prior variance of kappa and eta, once excited, after mu moved by more "
                       "than 0.1 (new ground); 0: no reopening"));
  schema.add(
      {.key = keys::kGatingEnabled,
       .type = runtime::ParameterType::boolean,
       .default_value = d.gating_enabled,
       .doc = "chi-square innovation gate on each GNSS fix against the window's prediction"});
  schema.add(real_spec(keys::kGatingProbability, d.gate_probability, 0.5, 0.999999, "",
                       "probability that a consistent fix passes the gate"));
  schema.add(real_spec(keys::kGatingModelError, d.gate_model_error_m, 0.0, 100.0, "m",
                       "standard deviation per GNSS coordinate of the model's one-period error, "
                       "added to the prediction's covariance"));
  schema.add({.key = keys::kGatingRestart,
              .type = runtime::ParameterType::integer,
              .default_value = std::int64_t{d.gate_restart_after_rejections},
              .minimum = 0.0,
              .maximum = 1000000.0,
              .doc = "consecutive rejected fixes that agree with each other after which the window "
                     "restarts from the fix, keeping heading, speed and traction (0: never)"});
  schema.add(real_spec(keys::kGatingConsistency, d.gate_restart_consistency_m, 1e-6, 100.0, "m",
                       "refused fixes agree when their innovations differ by at most this per "
                       "coordinate"));
  schema.add({.key = keys::kDrawbarModel,
              .type = runtime::ParameterType::string,
              .default_value = std::string("link_yaw"),
              .choices = {"per_interval", "window_constant", "link_yaw"},
              .doc = "beta from the state's hitch-link yaw (beta = psi^t - link yaw), per "
                     "interval like the inputs, or once per window as the paper's p"});
  schema.add(real_spec(keys::kInitialTraction, d.initial_traction, 0.0, 1.0, "",
                       "mu = kappa = eta assumed at the start"));
  schema.add(real_spec(keys::kDrawbarLimit, d.drawbar_limit_rad, 1e-3, 1.5, "rad",
                       "bound |beta| <= limit (paper: 20 deg)"));
  return schema;
}

namespace {
/// arrival.*: D_update, d_hold and the excitation scales.
std::optional<runtime::ParameterIssue> read_arrival(const runtime::ParameterSet& parameters,
                                                    NmheOptions& read) {
  for (const auto& [key, target] :
       {std::pair{keys::kDUpdate, &read.d_update}, std::pair{keys::kDHold, &read.d_hold}}) {
    if (!parameters.contains(key)) continue;
    const std::vector<double>& d = parameters.reals(key);
    if (d.size() != static_cast<std::size_t>(kDUpdateSize)) {
      return runtime::ParameterIssue{key, "must hold " + std::to_string(kDUpdateSize) +
                                              " values, got " + std::to_string(d.size())};
    }
    for (int i = 0; i < kDUpdateSize; ++i) (*target)[i] = d[i];
  }
  read.hold_unexcited = boolean_or(parameters, keys::kHoldUnexcited, read.hold_unexcited);
  read.excitation_speed_mps =
      real_or(parameters, keys::kExcitationSpeed, read.excitation_speed_mps);
  read.excitation_yaw_rate_rad_per_s =
      real_or(parameters, keys::kExcitationYawRate, read.excitation_yaw_rate_rad_per_s);
  read.hold_memory_s = real_or(parameters, keys::kHoldMemory, read.hold_memory_s);
  read.relearn_variance = real_or(parameters, keys::kRelearnVariance, read.relearn_variance);
  return std::nullopt;
}

/// gating.*: the innovation gate on the GNSS fixes.
void read_gating(const runtime::ParameterSet& parameters, NmheOptions& read) {
  read.gating_enabled = boolean_or(parameters, keys::kGatingEnabled, read.gating_enabled);
  read.gate_probability = real_or(parameters, keys::kGatingProbability, read.gate_probability);
  read.gate_model_error_m = real_or(parameters, keys::kGatingModelError, read.gate_model_error_m);
  read.gate_restart_after_rejections = static_cast<int>(
      integer_or(parameters, keys::kGatingRestart, read.gate_restart_after_rejections));
  read.gate_restart_consistency_m =
      real_or(parameters, keys::kGatingConsistency, read.gate_restart_consistency_m);
}

/// The options as read, or the first issue reading or checking them.
std::optional<runtime::ParameterIssue> read_checked(const runtime::ParameterSet& parameters,
                                                    double period_s, NmheOptions& read) {
  try {
    read = NmheOptions{};
    read.period_s = period_s;
    read.horizon_s = real_or(parameters, keys::kHorizon, read.horizon_s);
    read.rk4_steps = static_cast<int>(integer_or(parameters, keys::kRk4Steps, read.rk4_steps));
    read.qp_solver = string_or(parameters, keys::kQpSolver, read.qp_solver);
    read.qp_max_iterations =
        static_cast<int>(integer_or(parameters, keys::kQpMaxIterations, read.qp_max_iterations));
    read.qp_tolerance = real_or(parameters, keys::kQpTolerance, read.qp_tolerance);
    read.qp_prepared_recursion =
        boolean_or(parameters, keys::kQpPreparedRecursion, read.qp_prepared_recursion);
    read.sigma_position_m = real_or(parameters, keys::kSigmaPosition, read.sigma_position_m);
    read.sigma_speed_mps = real_or(parameters, keys::kSigmaSpeed, read.sigma_speed_mps);
    read.sigma_tractor_steering_rad =
        real_or(parameters, keys::kSigmaTractorSteering, read.sigma_tractor_steering_rad);
    read.sigma_trailer_steering_rad =
        real_or(parameters, keys::kSigmaTrailerSteering, read.sigma_trailer_steering_rad);
    read.sigma_hydrostat_pct = real_or(parameters, keys::kSigmaHydrostat, read.sigma_hydrostat_pct);
    read.sigma_drawbar_rad = real_or(parameters, keys::kSigmaDrawbar, read.sigma_drawbar_rad);
    if (auto arrival = read_arrival(parameters, read)) return arrival;
    read_gating(parameters, read);
    const std::string drawbar = string_or(parameters, keys::kDrawbarModel, "link_yaw");
    if (drawbar == "per_interval") {
      read.drawbar_model = DrawbarModel::per_interval;
    } else if (drawbar == "window_constant") {
      read.drawbar_model = DrawbarModel::window_constant;
    } else if (drawbar == "link_yaw") {
      read.drawbar_model = DrawbarModel::link_yaw;
    } else {
      return runtime::ParameterIssue{
          keys::kDrawbarModel,
          "\"" + drawbar + "\" must be \"per_interval\", \"window_constant\" or \"link_yaw\""};
    }
    read.initial_traction = real_or(parameters, keys::kInitialTraction, read.initial_traction);
    read.drawbar_limit_rad = real_or(parameters, keys::kDrawbarLimit, read.drawbar_limit_rad);
    return first_issue(read);
  } catch (const std::out_of_range& error) {
    return runtime::ParameterIssue{"", error.what()};
  }
}
}  // namespace

std::vector<runtime::ParameterIssue> option_issues(const runtime::ParameterSet& parameters,
                                                   double period_s) {
  NmheOptions read;
  std::optional<runtime::ParameterIssue> issue = read_checked(parameters, period_s, read);
  if (!issue) return {};
  return {std::move(*issue)};
}

runtime::Status read_options(const runtime::ParameterSet& parameters, double period_s,
                             NmheOptions& options) {
  NmheOptions read;
  const std::optional<runtime::ParameterIssue> issue = read_checked(parameters, period_s, read);
  if (issue) return runtime::issues_status("nmhe", {*issue});
  options = read;
  return runtime::Status::ok();
}

}  // namespace furrow::nmhe
