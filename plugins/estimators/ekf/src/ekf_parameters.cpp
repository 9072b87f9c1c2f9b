#include "furrow/ekf/ekf_parameters.hpp"

#include <string>

namespace furrow::ekf {

namespace {
using Binding = runtime::ParameterBinding<EkfOptions>;

/// The traction's keys: mode, random walk, start, bounds and excitation.
void bind_traction(Binding& b) {
  b.choice(keys::kTraction, &EkfOptions::traction,
           {{"estimated", TractionMode::estimated}, {"fixed", TractionMode::fixed}},
           "mu, kappa, eta: bounded random-walk states, or fixed at 1 (the paper's EKF)");
  b.real(keys::kProcessMu, &EkfOptions::process_mu_per_sqrt_s, {.minimum = 0.0}, "1/sqrt(s)",
         "random-walk intensity of mu at full excitation");
  b.real(keys::kProcessKappa, &EkfOptions::process_kappa_per_sqrt_s, {.minimum = 0.0}, "1/sqrt(s)",
         "random-walk intensity of kappa at full excitation");
  b.real(keys::kProcessEta, &EkfOptions::process_eta_per_sqrt_s, {.minimum = 0.0}, "1/sqrt(s)",
         "random-walk intensity of eta at full excitation");
  b.real(keys::kInitialTraction, &EkfOptions::initial_traction, {kMinTractionBound, 1.0}, "",
         "mu, kappa and eta at the first fix");
  b.real(keys::kInitialTractionStd, &EkfOptions::initial_traction_std, {.minimum = kMinStd}, "",
         "initial standard deviation of mu, kappa and eta");
  b.real(keys::kTractionMin, &EkfOptions::traction_min, {kMinTractionBound, 1.0}, "",
         "lower bound of mu, kappa and eta (kept by projection)");
  b.real(keys::kTractionMax, &EkfOptions::traction_max, {kMinTractionBound, 1.0}, "",
         "upper bound of mu, kappa and eta (kept by projection)");
  b.boolean(keys::kHoldUnexcited, &EkfOptions::hold_unexcited,
            "random walk of each traction coefficient only as far as the data excite it");
  b.real(keys::kHoldBelow, &EkfOptions::hold_below_excitation, {0.0, 1.0}, "",
         "excitation below which a coefficient is also held against the updates");
  b.real(keys::kEtaFollowsKappa, &EkfOptions::unexcited_eta_follows_kappa_s, {0.0, 3600.0}, "s",
         "time constant with which a held eta relaxes towards a learning kappa (the same ground "
         "under both axles); 0: off");
  b.real(keys::kExcitationSpeed, &EkfOptions::excitation_speed_mps, {.minimum = kMinStd}, "m/s",
         "ground speed from which mu is fully excited");
  b.real(keys::kExcitationYawRate, &EkfOptions::excitation_yaw_rate_rad_per_s, {.minimum = kMinStd},
         "rad/s", "yaw rate per unit kappa (eta) from which kappa (eta) is fully excited");
  b.real(keys::kExcitationSteeringTime, &EkfOptions::excitation_steering_time_constant_s,
         {.minimum = 0.0}, "s", "time constant of the mean steering the excitation sees");
}

/// Process and measurement noise, and the initial standard deviations.
void bind_noise(Binding& b) {
  b.real(keys::kProcessPosition, &EkfOptions::process_position_m_per_sqrt_s, {.minimum = 0.0},
         "m/sqrt(s)",
         "process noise intensity of the four positions (variance per period: std^2 * period)");
  b.real(keys::kProcessYaw, &EkfOptions::process_yaw_rad_per_sqrt_s, {.minimum = 0.0},
         "rad/sqrt(s)", "process noise intensity of the two yaw angles");
  b.real(keys::kProcessSpeed, &EkfOptions::process_speed_mps_per_sqrt_s, {.minimum = 0.0},
         "m/s/sqrt(s)", "process noise intensity of the wheel speed");
  b.real(keys::kGnssPosition, &EkfOptions::gnss_position_std_m, {.minimum = kMinStd}, "m",
         "standard deviation of each GNSS coordinate (paper: 0.03 m)");
  b.real(keys::kSpeed, &EkfOptions::speed_std_mps, {.minimum = kMinStd}, "m/s",
         "standard deviation of the wheel-speed measurement (paper: 0.1 m/s)");
  b.real(keys::kInitialPosition, &EkfOptions::initial_position_std_m, {.minimum = kMinStd}, "m",
         "initial standard deviation of each position");
  b.real(keys::kInitialYaw, &EkfOptions::initial_yaw_std_rad, {.minimum = kMinStd}, "rad",
         "initial standard deviation of each yaw angle");
  b.real(keys::kInitialSpeed, &EkfOptions::initial_speed_std_mps, {.minimum = kMinStd}, "m/s",
         "initial standard deviation of the wheel speed");
}

Binding make_binding() {
  Binding b;
  b.choice(keys::kPredictionInput, &EkfOptions::prediction_input,
           {{"measured", PredictionInput::measured}, {"commanded", PredictionInput::commanded}},
           "input of the prediction: actuator positions in y_k, or the command u_{k-1}");
  bind_traction(b);
  b.integer(keys::kRk4Substeps, &EkfOptions::rk4_substeps, {1.0, double{kMaxRk4Substeps}},
            "RK4 steps per control period in the prediction");
  bind_noise(b);
  b.boolean(keys::kGatingEnabled, &EkfOptions::gating_enabled,
            "reject measurement groups whose NIS exceeds their chi-square gate");
  b.real(keys::kGateProbability, &EkfOptions::gate_probability,
         {kMinGateProbability, kMaxGateProbability}, "",
         "probability that a consistent innovation passes its gate");
  b.integer(keys::kReinitialiseAfter, &EkfOptions::reinitialise_after_rejections,
            {0.0, double{kMaxReinitialiseAfterRejections}},
            "consecutive GNSS rejections that restart the filter from the current fix (0: never)");
  return b;
}
}  // namespace

const runtime::ParameterBinding<EkfOptions>& ekf_binding() {
  static const Binding binding = make_binding();
  return binding;
}

runtime::ParameterSchema ekf_parameter_schema() {
  return ekf_binding().schema();
}

std::vector<runtime::ParameterIssue> read_options(const runtime::ParameterSet& parameters,
                                                  double period_s, EkfOptions& options) {
  return ekf_binding().read_checked(parameters, options, [period_s](EkfOptions& read) {
    read.period_s = period_s;
    return relation_issues(read);
  });
}

}  // namespace furrow::ekf
