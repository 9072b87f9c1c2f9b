#include "furrow/ekf/ekf_parameters.hpp"

#include <stdexcept>
#include <string>

#include "furrow/estimators/parameter_helpers.hpp"

namespace furrow::ekf {

using estimators::real_spec;
using estimators::sigma_spec;

namespace {
/// The traction's keys: mode, random walk, start, bounds and excitation.
void add_traction_specs(const EkfOptions& d, runtime::ParameterSchema& schema) {
  schema.add(
      {.key = keys::kTraction,
       .type = runtime::ParameterType::string,
       .default_value = std::string("estimated"),
       .choices = {"estimated", "fixed"},
       .doc = "mu, kappa, eta: bounded random-walk states, or fixed at 1 (the paper's EKF)"});
  schema.add(real_spec(keys::kProcessMu, d.process_mu_per_sqrt_s, 0.0, std::nullopt, "1/sqrt(s)",
                       "random-walk intensity of mu at full excitation"));
  schema.add(real_spec(keys::kProcessKappa, d.process_kappa_per_sqrt_s, 0.0, std::nullopt,
                       "1/sqrt(s)", "random-walk intensity of kappa at full excitation"));
  schema.add(real_spec(keys::kProcessEta, d.process_eta_per_sqrt_s, 0.0, std::nullopt, "1/sqrt(s)",
                       "random-walk intensity of eta at full excitation"));
  schema.add(real_spec(keys::kInitialTraction, d.initial_traction, kMinTractionBound, 1.0, "",
                       "mu, kappa and eta at the first fix"));
  schema.add(real_spec(keys::kInitialTractionStd, d.initial_traction_std, kMinStd, std::nullopt, "",
                       "initial standard deviation of mu, kappa and eta"));
  schema.add(real_spec(keys::kTractionMin, d.traction_min, kMinTractionBound, 1.0, "",
                       "lower bound of mu, kappa and eta (kept by projection)"));
  schema.add(real_spec(keys::kTractionMax, d.traction_max, kMinTractionBound, 1.0, "",
                       "upper bound of mu, kappa and eta (kept by projection)"));
  schema.add({.key = keys::kHoldUnexcited,
              .type = runtime::ParameterType::boolean,
              .default_value = d.hold_unexcited,
              .doc = "random walk of each traction coefficient only as far as the data excite it"});
  schema.add(real_spec(keys::kHoldBelow, d.hold_below_excitation, 0.0, 1.0, "",
                       "excitation below which a coefficient is also held against the updates"));
  schema.add(real_spec(keys::kEtaFollowsKappa, d.unexcited_eta_follows_kappa_s, 0.0, 3600.0, "s",
                       "time constant with which a held eta relaxes towards a learning kappa "
                       "(the same ground under both axles); 0: off"));
  schema.add(real_spec(keys::kExcitationSpeed, d.excitation_speed_mps, kMinStd, std::nullopt, "m/s",
                       "ground speed from which mu is fully excited"));
  schema.add(real_spec(keys::kExcitationYawRate, d.excitation_yaw_rate_rad_per_s, kMinStd,
                       std::nullopt, "rad/s",
                       "yaw rate per unit kappa (eta) from which kappa (eta) is fully excited"));
  schema.add(real_spec(keys::kExcitationSteeringTime, d.excitation_steering_time_constant_s, 0.0,
                       std::nullopt, "s",
                       "time constant of the mean steering the excitation sees"));
}

/// traction: "estimated" or "fixed" into `mode`; false for any other text.
bool read_traction_mode(const std::string& text, TractionMode& mode) {
  if (text == "estimated") {
    mode = TractionMode::estimated;
  } else if (text == "fixed") {
    mode = TractionMode::fixed;
  } else {
    return false;
  }
  return true;
}

void read_traction(const runtime::ParameterSet& parameters, EkfOptions& read) {
  read.process_mu_per_sqrt_s = parameters.real(keys::kProcessMu);
  read.process_kappa_per_sqrt_s = parameters.real(keys::kProcessKappa);
  read.process_eta_per_sqrt_s = parameters.real(keys::kProcessEta);
  read.initial_traction = parameters.real(keys::kInitialTraction);
  read.initial_traction_std = parameters.real(keys::kInitialTractionStd);
  read.traction_min = parameters.real(keys::kTractionMin);
  read.traction_max = parameters.real(keys::kTractionMax);
  read.hold_unexcited = parameters.boolean(keys::kHoldUnexcited);
  read.hold_below_excitation = parameters.real(keys::kHoldBelow);
  read.unexcited_eta_follows_kappa_s = parameters.real(keys::kEtaFollowsKappa);
  read.excitation_speed_mps = parameters.real(keys::kExcitationSpeed);
  read.excitation_yaw_rate_rad_per_s = parameters.real(keys::kExcitationYawRate);
  read.excitation_steering_time_constant_s = parameters.real(keys::kExcitationSteeringTime);
}
}  // namespace

runtime::ParameterSchema ekf_parameter_schema() {
  const EkfOptions defaults;
  runtime::ParameterSchema schema;
  schema.add({.key = keys::kPredictionInput,
              .type = runtime::ParameterType::string,
              .default_value = std::string("measured"),
              .choices = {"measured", "commanded"},
              .doc = "input of the prediction: actuator positions in y_k, or the command u_{k-1}"});
  add_traction_specs(defaults, schema);
  schema.add({.key = keys::kRk4Substeps,
              .type = runtime::ParameterType::integer,
              .default_value = std::int64_t{defaults.rk4_substeps},
              .minimum = 1.0,
              .maximum = static_cast<double>(kMaxRk4Substeps),
              .doc = "RK4 steps per control period in the prediction"});
  schema.add(real_spec(keys::kProcessPosition, defaults.process_position_m_per_sqrt_s, 0.0,
                       std::nullopt, "m/sqrt(s)",
                       "process noise intensity of the four positions (variance per period: "
                       "std^2 * period)"));
  schema.add(real_spec(keys::kProcessYaw, defaults.process_yaw_rad_per_sqrt_s, 0.0, std::nullopt,
                       "rad/sqrt(s)", "process noise intensity of the two yaw angles"));
  schema.add(real_spec(keys::kProcessSpeed, defaults.process_speed_mps_per_sqrt_s, 0.0,
                       std::nullopt, "m/s/sqrt(s)", "process noise intensity of the wheel speed"));
  schema.add(sigma_spec(keys::kGnssPosition, defaults.gnss_position_std_m, kMinStd, "m",
                        "standard deviation of each GNSS coordinate (paper: 0.03 m)"));
  schema.add(sigma_spec(keys::kSpeed, defaults.speed_std_mps, kMinStd, "m/s",
                        "standard deviation of the wheel-speed measurement (paper: 0.1 m/s)"));
  schema.add(real_spec(keys::kInitialPosition, defaults.initial_position_std_m, kMinStd,
                       std::nullopt, "m", "initial standard deviation of each position"));
  schema.add(real_spec(keys::kInitialYaw, defaults.initial_yaw_std_rad, kMinStd, std::nullopt,
                       "rad", "initial standard deviation of each yaw angle"));
  schema.add(real_spec(keys::kInitialSpeed, defaults.initial_speed_std_mps, kMinStd, std::nullopt,
                       "m/s", "initial standard deviation of the wheel speed"));
  schema.add({.key = keys::kGatingEnabled,
              .type = runtime::ParameterType::boolean,
              .default_value = defaults.gating_enabled,
              .doc = "reject measurement groups whose NIS exceeds their chi-square gate"});
  schema.add(real_spec(keys::kGateProbability, defaults.gate_probability, kMinGateProbability,
                       kMaxGateProbability, "",
                       "probability that a consistent innovation passes its gate"));
  schema.add({.key = keys::kReinitialiseAfter,
              .type = runtime::ParameterType::integer,
              .default_value = std::int64_t{defaults.reinitialise_after_rejections},
              .minimum = 0.0,
              .maximum = static_cast<double>(kMaxReinitialiseAfterRejections),
              .doc = "consecutive GNSS rejections that restart the filter from the current fix "
                     "(0: never)"});
  return schema;
}

runtime::Status read_options(const runtime::ParameterSet& parameters, double period_s,
                             EkfOptions& options) {
  try {
    EkfOptions read;
    read.period_s = period_s;
    const std::string& input = parameters.string(keys::kPredictionInput);
    if (input == "measured") {
      read.prediction_input = PredictionInput::measured;
    } else if (input == "commanded") {
      read.prediction_input = PredictionInput::commanded;
    } else {
      return runtime::Status::error(std::string("ekf: ") + keys::kPredictionInput + " = \"" +
                                    input + "\" must be \"measured\" or \"commanded\"");
    }
    const std::string& traction = parameters.string(keys::kTraction);
    if (!read_traction_mode(traction, read.traction)) {
      return runtime::Status::error(std::string("ekf: ") + keys::kTraction + " = \"" + traction +
                                    "\" must be \"estimated\" or \"fixed\"");
    }
    read_traction(parameters, read);
    const std::int64_t substeps = parameters.integer(keys::kRk4Substeps);
    if (substeps < 1 || substeps > kMaxRk4Substeps) {
      return runtime::Status::error(std::string("ekf: ") + keys::kRk4Substeps + " = " +
                                    std::to_string(substeps) + " must lie in [1, " +
                                    std::to_string(kMaxRk4Substeps) + "]");
    }
    read.rk4_substeps = static_cast<int>(substeps);
    read.process_position_m_per_sqrt_s = parameters.real(keys::kProcessPosition);
    read.process_yaw_rad_per_sqrt_s = parameters.real(keys::kProcessYaw);
    read.process_speed_mps_per_sqrt_s = parameters.real(keys::kProcessSpeed);
    read.gnss_position_std_m = parameters.real(keys::kGnssPosition);
    read.speed_std_mps = parameters.real(keys::kSpeed);
    read.initial_position_std_m = parameters.real(keys::kInitialPosition);
    read.initial_yaw_std_rad = parameters.real(keys::kInitialYaw);
    read.initial_speed_std_mps = parameters.real(keys::kInitialSpeed);
    read.gating_enabled = parameters.boolean(keys::kGatingEnabled);
    read.gate_probability = parameters.real(keys::kGateProbability);
    const std::int64_t reinitialise_after = parameters.integer(keys::kReinitialiseAfter);
    if (reinitialise_after < 0 || reinitialise_after > kMaxReinitialiseAfterRejections) {
      return runtime::Status::error(std::string("ekf: ") + keys::kReinitialiseAfter + " = " +
                                    std::to_string(reinitialise_after) + " must lie in [0, " +
                                    std::to_string(kMaxReinitialiseAfterRejections) + "]");
    }
    read.reinitialise_after_rejections = static_cast<int>(reinitialise_after);
    runtime::Status valid = validate(read);
    if (!valid) return valid;
    options = read;
    return runtime::Status::ok();
  } catch (const std::out_of_range& error) {
    return runtime::Status::error(std::string("ekf: ") + error.what());
  }
}

}  // namespace furrow::ekf
