#include "furrow/ekf/ekf_options.hpp"

#include <cmath>
#include <string>

#include "furrow/runtime/parameters.hpp"

namespace furrow::ekf {

namespace {
std::string number(double value) {
  return runtime::to_toml_text(runtime::ParameterValue(value));
}

class Violations {
 public:
  void require_at_least(const char* key, double value, double minimum, const char* unit) {
    if (!(std::isfinite(value) && value >= minimum)) {
      add(std::string(key) + " = " + number(value) + " must be >= " + number(minimum) + unit);
    }
  }
  void require_within(const char* key, double value, double minimum, double maximum,
                      const char* unit) {
    if (!(std::isfinite(value) && value >= minimum && value <= maximum)) {
      add(std::string(key) + " = " + number(value) + " must lie in [" + number(minimum) + ", " +
          number(maximum) + "]" + unit);
    }
  }
  void add(const std::string& message) { text_ += (text_.empty() ? "" : "; ") + message; }
  runtime::Status status() const {
    return text_.empty() ? runtime::Status::ok() : runtime::Status::error("ekf: " + text_);
  }

 private:
  std::string text_;
};

void validate_traction(const EkfOptions& options, Violations& violations) {
  violations.require_at_least(keys::kProcessMu, options.process_mu_per_sqrt_s, 0.0, " /sqrt(s)");
  violations.require_at_least(keys::kProcessKappa, options.process_kappa_per_sqrt_s, 0.0,
                              " /sqrt(s)");
  violations.require_at_least(keys::kProcessEta, options.process_eta_per_sqrt_s, 0.0, " /sqrt(s)");
  violations.require_within(keys::kTractionMin, options.traction_min, kMinTractionBound, 1.0, "");
  violations.require_within(keys::kTractionMax, options.traction_max, kMinTractionBound, 1.0, "");
  if (options.traction_min >= options.traction_max) {
    violations.add(std::string(keys::kTractionMin) + " = " + number(options.traction_min) +
                   " must be < " + keys::kTractionMax + " = " + number(options.traction_max));
  }
  violations.require_within(keys::kInitialTraction, options.initial_traction, options.traction_min,
                            options.traction_max, "");
  violations.require_at_least(keys::kInitialTractionStd, options.initial_traction_std, kMinStd, "");
  violations.require_within(keys::kHoldBelow, options.hold_below_excitation, 0.0, 1.0, "");
  violations.require_within(keys::kEtaFollowsKappa, options.unexcited_eta_follows_kappa_s, 0.0,
                            3600.0, " s");
  violations.require_at_least(keys::kExcitationSpeed, options.excitation_speed_mps, kMinStd,
                              " m/s");
  violations.require_at_least(keys::kExcitationYawRate, options.excitation_yaw_rate_rad_per_s,
                              kMinStd, " rad/s");
  violations.require_at_least(keys::kExcitationSteeringTime,
                              options.excitation_steering_time_constant_s, 0.0, " s");
}
}  // namespace

runtime::Status validate(const EkfOptions& options) {
  Violations violations;
  if (!(std::isfinite(options.period_s) && options.period_s > 0.0)) {
    violations.add("control period = " + number(options.period_s) + " s must be > 0 s");
  }
  if (options.rk4_substeps < 1 || options.rk4_substeps > kMaxRk4Substeps) {
    violations.add(std::string(keys::kRk4Substeps) + " = " + std::to_string(options.rk4_substeps) +
                   " must lie in [1, " + std::to_string(kMaxRk4Substeps) + "]");
  }
  violations.require_at_least(keys::kProcessPosition, options.process_position_m_per_sqrt_s, 0.0,
                              " m/sqrt(s)");
  violations.require_at_least(keys::kProcessYaw, options.process_yaw_rad_per_sqrt_s, 0.0,
                              " rad/sqrt(s)");
  violations.require_at_least(keys::kProcessSpeed, options.process_speed_mps_per_sqrt_s, 0.0,
                              " m/s/sqrt(s)");
  violations.require_at_least(keys::kGnssPosition, options.gnss_position_std_m, kMinStd, " m");
  violations.require_at_least(keys::kSpeed, options.speed_std_mps, kMinStd, " m/s");
  violations.require_at_least(keys::kInitialPosition, options.initial_position_std_m, kMinStd,
                              " m");
  violations.require_at_least(keys::kInitialYaw, options.initial_yaw_std_rad, kMinStd, " rad");
  violations.require_at_least(keys::kInitialSpeed, options.initial_speed_std_mps, kMinStd, " m/s");
  if (options.reinitialise_after_rejections < 0 ||
      options.reinitialise_after_rejections > kMaxReinitialiseAfterRejections) {
    violations.add(std::string(keys::kReinitialiseAfter) + " = " +
                   std::to_string(options.reinitialise_after_rejections) + " must lie in [0, " +
                   std::to_string(kMaxReinitialiseAfterRejections) + "]");
  }
  validate_traction(options, violations);
  violations.require_within(keys::kGateProbability, options.gate_probability, kMinGateProbability,
                            kMaxGateProbability, "");
  return violations.status();
}

}  // namespace furrow::ekf
