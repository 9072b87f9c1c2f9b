#include "furrow/nmhe/nmhe_options.hpp"

#include <cmath>
#include <optional>
#include <string>

#include "furrow/runtime/parameters.hpp"

namespace furrow::nmhe {

int NmheOptions::intervals() const noexcept {
  if (!(period_s > 0.0) || !(horizon_s > 0.0)) return 0;
  const double ratio = horizon_s / period_s;
  const double whole = std::round(ratio);
  if (std::abs(ratio - whole) > 1e-6 * ratio || whole < 1.0 || whole > kMaxIntervals) return 0;
  return static_cast<int>(whole);
}

namespace {
runtime::ParameterIssue error(const std::string& key, const std::string& what) {
  return {key, what};
}
std::string number(double value) {
  return runtime::to_toml_text(runtime::ParameterValue(value));
}
bool positive(double value) {
  return value > 0.0 && std::isfinite(value);
}
}  // namespace

std::optional<runtime::ParameterIssue> first_issue(const NmheOptions& o) {
  if (!positive(o.period_s)) return error("period_s", "must be > 0 (the run's control period)");
  if (o.intervals() == 0) {
    return error(keys::kHorizon, number(o.horizon_s) + " s must be a whole number (1.." +
                                     std::to_string(kMaxIntervals) +
                                     ") of control periods run.period_s = " + number(o.period_s) +
                                     " s");
  }
  if (o.rk4_steps < 1 || o.rk4_steps > kMaxRk4Steps) {
    return error(keys::kRk4Steps, "must lie in [1, " + std::to_string(kMaxRk4Steps) + "]");
  }
  if (o.qp_solver != "riccati_ipm" && o.qp_solver != "sparse_ipm") {
    return error(keys::kQpSolver,
                 "= \"" + o.qp_solver + "\" must be \"riccati_ipm\" or \"sparse_ipm\"");
  }
  if (o.qp_max_iterations < 1) return error(keys::kQpMaxIterations, "must be >= 1");
  if (!positive(o.qp_tolerance)) return error(keys::kQpTolerance, "must be > 0");
  const std::pair<const char*, double> sigmas[] = {
      {keys::kSigmaPosition, o.sigma_position_m},
      {keys::kSigmaSpeed, o.sigma_speed_mps},
      {keys::kSigmaTractorSteering, o.sigma_tractor_steering_rad},
      {keys::kSigmaTrailerSteering, o.sigma_trailer_steering_rad},
      {keys::kSigmaHydrostat, o.sigma_hydrostat_pct},
      {keys::kSigmaDrawbar, o.sigma_drawbar_rad}};
  for (const auto& [key, value] : sigmas) {
    if (!positive(value)) return error(key, "must be > 0");
  }
  for (int i = 0; i < kDUpdateSize; ++i) {
    if (!positive(o.d_update[i])) {
      return error(keys::kDUpdate, "entry [" + std::to_string(i) + "] must be > 0");
    }
  }
  for (int i = 0; i < kDUpdateSize; ++i) {
    if (!positive(o.d_hold[i])) {
      return error(keys::kDHold, "entry [" + std::to_string(i) + "] must be > 0");
    }
  }
  if (!positive(o.excitation_speed_mps)) return error(keys::kExcitationSpeed, "must be > 0");
  if (!positive(o.excitation_yaw_rate_rad_per_s)) {
    return error(keys::kExcitationYawRate, "must be > 0");
  }
  if (!positive(o.hold_memory_s)) return error(keys::kHoldMemory, "must be > 0");
  if (!(o.relearn_variance >= 0.0 && o.relearn_variance <= 1.0)) {
    return error(keys::kRelearnVariance, "must lie in [0, 1]");
  }
  if (!(o.gate_probability >= 0.5 && o.gate_probability <= 0.999999)) {
    return error(keys::kGatingProbability, "must lie in [0.5, 0.999999]");
  }
  if (!(o.gate_model_error_m >= 0.0 && std::isfinite(o.gate_model_error_m))) {
    return error(keys::kGatingModelError, "must be >= 0");
  }
  if (o.gate_restart_after_rejections < 0) return error(keys::kGatingRestart, "must be >= 0");
  if (!(o.gate_restart_consistency_m > 0.0 && std::isfinite(o.gate_restart_consistency_m))) {
    return error(keys::kGatingConsistency, "must be > 0");
  }
  if (!(o.initial_traction >= 0.0 && o.initial_traction <= 1.0)) {
    return error(keys::kInitialTraction, "must lie in [0, 1]");
  }
  if (!(o.drawbar_limit_rad > 0.0 && o.drawbar_limit_rad < 1.5707963267948966)) {
    return error(keys::kDrawbarLimit, "must lie in (0, pi/2)");
  }
  return std::nullopt;
}

runtime::Status validate(const NmheOptions& options) {
  const std::optional<runtime::ParameterIssue> issue = first_issue(options);
  return issue ? runtime::issues_status("nmhe", {*issue}) : runtime::Status::ok();
}

}  // namespace furrow::nmhe
