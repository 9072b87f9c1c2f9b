#pragma once
// Synthetic truth for the EKF tests: the paper's model (full traction unless set otherwise),
// integrated by the same discrete map the filter predicts with, plus known Gaussian process noise,
// observed through GNSS and wheel speed with the paper's measurement noise. Actuator positions and
// beta are reported exactly (they are inputs to the filter, not fused measurements).
//
// beta is the geometric articulation of the truth, beta = psi^t - psi^i - eta delta^i, taken at the
// start of each period and held over it: with it, eq. (1)'s trailer yaw rate is restoring and
// the trailer follows the tractor as a towed trailer does.
//
// Timing follows the loop: y_k reports the actuator positions and beta held over
// (t_{k-1}, t_k], and previous_command() is u_{k-1}.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

#include "furrow/ekf/discrete_model.hpp"
#include "furrow/model/adaptive_kinematic_model.hpp"
#include "furrow/model/vehicle_constants.hpp"
#include "furrow/runtime/signals.hpp"

namespace furrow::ekf::testing {

struct SyntheticVehicleOptions {
  double period_s = 0.2;
  int rk4_substeps = 1;
  double process_position_m_per_sqrt_s = 0.05;
  double process_yaw_rad_per_sqrt_s = 0.05;
  double process_speed_mps_per_sqrt_s = 0.1;
  double gnss_std_m = 0.03;
  double speed_std_mps = 0.1;
  double initial_yaw_rad = 0.3;
  double initial_speed_mps = 0.9;
  std::uint64_t seed = 1;
  /// The truth's traction (set_traction changes it on the way).
  double mu = 1.0;
  double kappa = 1.0;
  double eta = 1.0;
  /// Added to the reported tractor steering: an actuator sensor's offset.
  double steering_bias_rad = 0.0;
};

/// Inputs as functions of time: slow sinusoids that keep the vehicle turning.
struct Excitation {
  double tractor_steer_amplitude_rad = 0.25;
  double trailer_steer_amplitude_rad = 0.1;
  double hydrostat_mean_pct = 60.0;
  double hydrostat_amplitude_pct = 10.0;

  model::InputVector input(double time_s) const {
    constexpr double two_pi = 2.0 * std::numbers::pi;
    return model::InputVector(
        tractor_steer_amplitude_rad * std::sin(two_pi * time_s / 20.0),
        trailer_steer_amplitude_rad * std::sin(two_pi * time_s / 13.0),
        hydrostat_mean_pct + hydrostat_amplitude_pct * std::sin(two_pi * time_s / 30.0));
  }
};

class SyntheticVehicle {
 public:
  SyntheticVehicle(const SyntheticVehicleOptions& options, const Excitation& excitation = {},
                   const model::VehicleConstants& vehicle = {})
      : options_(options),
        excitation_(excitation),
        integrator_(make_period_integrator(vehicle, options.period_s, options.rk4_substeps)),
        random_(options.seed) {
    // Aligned start: the tractor's rear wheel L^d + L^i ahead of the trailer's wheel.
    const double length_m = vehicle.hitch_offset_m + vehicle.trailer_length_m;
    const double yaw = options.initial_yaw_rad;
    truth_ << length_m * std::cos(yaw), length_m * std::sin(yaw), yaw, 0.0, 0.0, yaw,
        options.initial_speed_mps;
    previous_command_.input = excitation_.input(0.0);
    previous_beta_rad_ = articulation_rad(previous_command_.input);
    sample();
  }

  /// Applies u_k = excitation(t_k) over one period, then samples y_{k+1}.
  void advance() { advance_with(excitation_.input(time_s_)); }

  /// Applies `input` as u_k over one period, then samples y_{k+1}.
  void advance_with(const model::InputVector& input) {
    const double beta = articulation_rad(input);
    const model::ParameterVector p(options_.mu, options_.kappa, options_.eta, beta);
    model::StateVector next;
    integrator_.simulate(truth_, input, p, next);
    truth_ = next;
    const double root_period = std::sqrt(options_.period_s);
    const double position_std = options_.process_position_m_per_sqrt_s * root_period;
    const double yaw_std = options_.process_yaw_rad_per_sqrt_s * root_period;
    for (int i : {model::state::xt, model::state::yt, model::state::xi, model::state::yi}) {
      truth_(i) += position_std * gaussian();
    }
    truth_(model::state::psit) += yaw_std * gaussian();
    truth_(model::state::psii) += yaw_std * gaussian();
    truth_(model::state::v) += options_.process_speed_mps_per_sqrt_s * root_period * gaussian();
    time_s_ += options_.period_s;
    previous_command_.input = input;
    previous_beta_rad_ = beta;
    sample();
  }

  void set_traction(double mu, double kappa, double eta) {
    options_.mu = mu;
    options_.kappa = kappa;
    options_.eta = eta;
  }

  void set_steering_bias(double bias_rad) { options_.steering_bias_rad = bias_rad; }

  double time_s() const { return time_s_; }
  const model::StateVector& truth() const { return truth_; }
  const runtime::Measurement& measurement() const { return measurement_; }
  const runtime::Command& previous_command() const { return previous_command_; }
  /// The actuator positions held over the last period (what y_k reports).
  const model::InputVector& applied_input() const { return previous_command_.input; }

 private:
  double gaussian() { return normal_(random_); }

  double articulation_rad(const model::InputVector& input) const {
    return truth_(model::state::psit) - truth_(model::state::psii) -
           options_.eta * input(model::input::delta_i);
  }

  void sample() {
    namespace out = model::output;
    measurement_.time_s = time_s_;
    measurement_.values(out::xt) = truth_(model::state::xt) + options_.gnss_std_m * gaussian();
    measurement_.values(out::yt) = truth_(model::state::yt) + options_.gnss_std_m * gaussian();
    measurement_.values(out::xi) = truth_(model::state::xi) + options_.gnss_std_m * gaussian();
    measurement_.values(out::yi) = truth_(model::state::yi) + options_.gnss_std_m * gaussian();
    measurement_.values(out::v) = truth_(model::state::v) + options_.speed_std_mps * gaussian();
    measurement_.values(out::delta_t) =
        previous_command_.input(model::input::delta_t) + options_.steering_bias_rad;
    measurement_.values(out::delta_i) = previous_command_.input(model::input::delta_i);
    measurement_.values(out::hp) = previous_command_.input(model::input::hp);
    measurement_.values(out::beta) = previous_beta_rad_;
    measurement_.valid.fill(true);
  }

  SyntheticVehicleOptions options_;
  Excitation excitation_;
  PeriodIntegrator integrator_;  ///< The filter's own map: the truth is what it models.
  std::mt19937_64 random_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  double time_s_ = 0.0;
  model::StateVector truth_;
  runtime::Command previous_command_{};
  double previous_beta_rad_ = 0.0;
  runtime::Measurement measurement_{};
};

/// Largest Euclidean position error of the tractor and the trailer reference points, m.
inline double position_error_m(const model::StateVector& estimate,
                               const model::StateVector& truth) {
  namespace s = model::state;
  const double tractor = std::hypot(estimate(s::xt) - truth(s::xt), estimate(s::yt) - truth(s::yt));
  const double trailer = std::hypot(estimate(s::xi) - truth(s::xi), estimate(s::yi) - truth(s::yi));
  return std::max(tractor, trailer);
}

}  // namespace furrow::ekf::testing
