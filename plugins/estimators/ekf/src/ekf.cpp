#include "furrow/ekf/ekf.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "furrow/ekf/traction_projection.hpp"
#include "furrow/model/adaptive_kinematic_model.hpp"

namespace furrow::ekf {

namespace {
using model::output::Index;
namespace output = model::output;
namespace state = model::state;

double square(double value) {
  return value * value;
}

bool channel_usable(const runtime::Measurement& measurement, Index channel) noexcept {
  return measurement.valid[channel] && std::isfinite(measurement.values(channel));
}

bool gnss_usable(const runtime::Measurement& measurement) noexcept {
  return channel_usable(measurement, output::xt) && channel_usable(measurement, output::yt) &&
         channel_usable(measurement, output::xi) && channel_usable(measurement, output::yi);
}

Eigen::Matrix<double, 4, kAugmentedSize> gnss_selection() {
  Eigen::Matrix<double, 4, kAugmentedSize> selection =
      Eigen::Matrix<double, 4, kAugmentedSize>::Zero();
  selection(0, state::xt) = 1.0;
  selection(1, state::yt) = 1.0;
  selection(2, state::xi) = 1.0;
  selection(3, state::yi) = 1.0;
  return selection;
}

Eigen::Matrix<double, 1, kAugmentedSize> speed_selection() {
  Eigen::Matrix<double, 1, kAugmentedSize> selection =
      Eigen::Matrix<double, 1, kAugmentedSize>::Zero();
  selection(0, state::v) = 1.0;
  return selection;
}

/// The prediction's integrator, once `options` passed validate() (so that its message, not the
/// integrator's, reports a bad period or step count).
PeriodIntegrator validated_integrator(const EkfOptions& options,
                                      const model::VehicleConstants& vehicle) {
  const runtime::Status valid = validate(options);
  if (!valid) throw std::invalid_argument(valid.message());
  return make_period_integrator(vehicle, options.period_s, options.rk4_substeps);
}
}  // namespace

Ekf::Ekf(const EkfOptions& options, const model::VehicleConstants& vehicle)
    : options_(options),
      integrator_(validated_integrator(options, vehicle)),
      gnss_selection_(gnss_selection()),
      speed_selection_(speed_selection()),
      random_walk_(options, vehicle) {
  const double position = square(options.process_position_m_per_sqrt_s) * options.period_s;
  const double yaw = square(options.process_yaw_rad_per_sqrt_s) * options.period_s;
  const double speed = square(options.process_speed_mps_per_sqrt_s) * options.period_s;
  AugmentedVector diagonal;
  diagonal << position, position, yaw, position, position, yaw, speed, 0.0, 0.0, 0.0;
  process_noise_ = diagonal.asDiagonal();
  gnss_noise_ = Eigen::Matrix4d::Identity() * square(options.gnss_position_std_m);
  speed_noise_(0, 0) = square(options.speed_std_mps);
  if (options.gating_enabled) {
    gnss_gate_ = InnovationGate(4, options.gate_probability);
    speed_gate_ = InnovationGate(1, options.gate_probability);
  }
}

void Ekf::reset() noexcept {
  initialised_ = false;
  state_.setZero();
  covariance_.setZero();
  random_walk_.reset();
}

runtime::TickStatus Ekf::feedback(const runtime::Measurement& measurement,
                                  const runtime::Command& previous_command,
                                  runtime::Estimate& estimate) noexcept {
  counters_.nis_gnss = 0.0;
  counters_.nis_speed = 0.0;
  counters_.gnss_used = false;
  counters_.speed_used = false;
  if (channel_usable(measurement, output::beta)) beta_rad_ = measurement.values(output::beta);
  const bool gnss = gnss_usable(measurement);

  runtime::TickStatus status = runtime::TickStatus::ok();
  bool numerically_broken = false;
  if (!initialised_) {
    if (!gnss) return runtime::TickStatus::failed("waiting for first GNSS fix");
    initialise(measurement, previous_command);
  } else {
    predict(prediction_input(measurement, previous_command), gnss);
    status = gnss ? update_gnss(measurement, previous_command, numerically_broken)
                  : runtime::TickStatus::degraded("no gnss fix: dead reckoning");
    update_speed(measurement, status, numerically_broken);
  }

  if (numerically_broken || !estimate_is_finite()) {
    reset();
    ++counters_.resets;
    return runtime::TickStatus::failed("non-finite estimate: filter reset");
  }
  publish(measurement.time_s, estimate);
  return status;
}

runtime::TickStatus Ekf::update_gnss(const runtime::Measurement& measurement,
                                     const runtime::Command& previous_command,
                                     bool& numerically_broken) noexcept {
  const Eigen::Vector4d innovation =
      Eigen::Vector4d(measurement.values(output::xt), measurement.values(output::yt),
                      measurement.values(output::xi), measurement.values(output::yi)) -
      gnss_selection_ * state_;
  const GroupOutcome outcome =
      update_group<4>(innovation, gnss_selection_, gnss_noise_, gnss_gate_, counters_.nis_gnss);
  counters_.gnss_used = outcome == GroupOutcome::applied;
  numerically_broken = numerically_broken || outcome == GroupOutcome::numerically_broken;
  if (outcome == GroupOutcome::applied) consecutive_gnss_rejections_ = 0;
  if (outcome != GroupOutcome::rejected) return runtime::TickStatus::ok();
  ++counters_.rejected_gnss;
  ++consecutive_gnss_rejections_;
  if (consecutive_gnss_rejections_ == options_.reinitialise_after_rejections) {
    initialise(measurement, previous_command);
    ++counters_.reinitialisations;
    return runtime::TickStatus::degraded("gnss rejected repeatedly: restarted from fix");
  }
  return runtime::TickStatus::degraded("gnss rejected by innovation gate");
}

void Ekf::update_speed(const runtime::Measurement& measurement, runtime::TickStatus& status,
                       bool& numerically_broken) noexcept {
  if (!channel_usable(measurement, output::v)) return;
  const Eigen::Matrix<double, 1, 1> innovation =
      Eigen::Matrix<double, 1, 1>(measurement.values(output::v) - state_(state::v));
  const GroupOutcome outcome =
      update_group<1>(innovation, speed_selection_, speed_noise_, speed_gate_, counters_.nis_speed);
  counters_.speed_used = outcome == GroupOutcome::applied;
  if (outcome == GroupOutcome::rejected) {
    ++counters_.rejected_speed;
    if (status.code == runtime::TickCode::ok) {
      status = runtime::TickStatus::degraded("speed rejected by innovation gate");
    }
  }
  numerically_broken = numerically_broken || outcome == GroupOutcome::numerically_broken;
}

void Ekf::publish(double time_s, runtime::Estimate& estimate) const noexcept {
  estimate.time_s = time_s;
  estimate.state = state_.head<model::kStateSize>();
  estimate.parameters << state_(augmented::mu), state_(augmented::kappa), state_(augmented::eta),
      beta_rad_;
  estimate.traction_estimated = options_.traction == TractionMode::estimated;
}

void Ekf::initialise(const runtime::Measurement& measurement,
                     const runtime::Command& previous_command) noexcept {
  const double xt = measurement.values(output::xt);
  const double yt = measurement.values(output::yt);
  const double xi = measurement.values(output::xi);
  const double yi = measurement.values(output::yi);
  // The trailer-to-tractor antenna vector points along psi^i when the vehicle is aligned.
  double trailer_yaw_rad = std::atan2(yt - yi, xt - xi);
  if (initialised_) {
    // A restart keeps the yaw continuous: the turn nearest to the previous estimate.
    const double previous_rad = state_(state::psii);
    trailer_yaw_rad += 2.0 * std::numbers::pi *
                       std::round((previous_rad - trailer_yaw_rad) / (2.0 * std::numbers::pi));
  }
  const double trailer_steer_rad = channel_usable(measurement, output::delta_i)
                                       ? measurement.values(output::delta_i)
                                       : previous_command.input(model::input::delta_i);
  // beta + delta^i = psi^t - psi^i (sign convention of the articulation).
  const double tractor_yaw_rad = trailer_yaw_rad + beta_rad_ + trailer_steer_rad;
  const double speed_mps =
      channel_usable(measurement, output::v) ? measurement.values(output::v) : 0.0;

  // A restart keeps the learnt traction and its variance: the ground has not changed.
  const bool estimated = options_.traction == TractionMode::estimated;
  const bool keep_traction = initialised_ && estimated;
  const Eigen::Vector3d traction =
      keep_traction ? Eigen::Vector3d(state_.tail<kTractionSize>())
                    : Eigen::Vector3d::Constant(estimated ? options_.initial_traction : 1.0);
  const Eigen::Vector3d traction_variance =
      keep_traction
          ? Eigen::Vector3d(covariance_.diagonal().tail<kTractionSize>())
          : Eigen::Vector3d::Constant(estimated ? square(options_.initial_traction_std) : 0.0);
  state_ << xt, yt, tractor_yaw_rad, xi, yi, trailer_yaw_rad, speed_mps, traction;
  consecutive_gnss_rejections_ = 0;
  const double position = square(options_.initial_position_std_m);
  const double yaw = square(options_.initial_yaw_std_rad);
  AugmentedVector diagonal;
  diagonal << position, position, yaw, position, position, yaw,
      square(options_.initial_speed_std_mps), traction_variance;
  covariance_ = diagonal.asDiagonal();
  initialised_ = true;
}

model::InputVector Ekf::prediction_input(const runtime::Measurement& measurement,
                                         const runtime::Command& previous_command) const noexcept {
  model::InputVector input = previous_command.input;
  if (options_.prediction_input == PredictionInput::measured) {
    if (channel_usable(measurement, output::delta_t)) {
      input(model::input::delta_t) = measurement.values(output::delta_t);
    }
    if (channel_usable(measurement, output::delta_i)) {
      input(model::input::delta_i) = measurement.values(output::delta_i);
    }
    if (channel_usable(measurement, output::hp)) {
      input(model::input::hp) = measurement.values(output::hp);
    }
  }
  return input;
}

void Ekf::predict(const model::InputVector& input, bool gnss) noexcept {
  AugmentedVector next;
  AugmentedMatrix jacobian;
  integrate_augmented_with_jacobian(integrator_, state_, input, beta_rad_, next, jacobian);
  AugmentedMatrix noise = process_noise_;
  if (options_.traction == TractionMode::estimated) {
    noise.diagonal().tail<kTractionSize>() = random_walk_.variance(state_, input, gnss);
    let_unexcited_eta_follow_kappa(next, jacobian);  // after variance(), which decides held()
  }
  state_ = next;
  const AugmentedMatrix propagated = jacobian * covariance_ * jacobian.transpose() + noise;
  covariance_ = 0.5 * (propagated + propagated.transpose());
}

void Ekf::let_unexcited_eta_follow_kappa(AugmentedVector& next,
                                         AugmentedMatrix& jacobian) const noexcept {
  const double time_constant_s = options_.unexcited_eta_follows_kappa_s;
  const bool* held = random_walk_.held();
  if (!(time_constant_s > 0.0) || !held[2] || held[1]) return;
  // eta' = eta + a (kappa - eta) over the period, a first-order relaxation towards kappa; its
  // Jacobian row is (1 - a) eta's + a kappa's.
  const double a = 1.0 - std::exp(-options_.period_s / time_constant_s);
  next(augmented::eta) += a * (next(augmented::kappa) - next(augmented::eta));
  jacobian.row(augmented::eta) =
      (1.0 - a) * jacobian.row(augmented::eta) + a * jacobian.row(augmented::kappa);
}

void Ekf::keep_traction_bounds() noexcept {
  if (options_.traction != TractionMode::estimated) return;
  if (project_traction(state_, covariance_, options_.traction_min, options_.traction_max)) {
    ++counters_.projections;
  }
}

template <int Dimension>
Ekf::GroupOutcome Ekf::update_group(
    const Eigen::Matrix<double, Dimension, 1>& innovation,
    const Eigen::Matrix<double, Dimension, kAugmentedSize>& selection,
    const Eigen::Matrix<double, Dimension, Dimension>& noise, const InnovationGate& gate,
    double& nis) noexcept {
  const Eigen::Matrix<double, Dimension, kAugmentedSize> selected_covariance =
      selection * covariance_;
  const Eigen::Matrix<double, Dimension, Dimension> innovation_covariance =
      selected_covariance * selection.transpose() + noise;
  const Eigen::LLT<Eigen::Matrix<double, Dimension, Dimension>> factor(innovation_covariance);
  if (factor.info() != Eigen::Success) return GroupOutcome::numerically_broken;
  nis = innovation.dot(factor.solve(innovation));
  if (!std::isfinite(nis)) return GroupOutcome::numerically_broken;
  if (!gate.accepts(nis)) return GroupOutcome::rejected;

  // K = P H^T S^-1 = (S^-1 H P)^T since P and S are symmetric.
  Eigen::Matrix<double, kAugmentedSize, Dimension> gain =
      factor.solve(selected_covariance).transpose();
  if (options_.traction == TractionMode::estimated) {
    // Held coefficients are consider parameters: no gain. The Joseph form below is the exact
    // covariance of any gain, so it stays right for this suboptimal one.
    for (int i = 0; i < kTractionSize; ++i) {
      if (random_walk_.held()[i]) gain.row(augmented::mu + i).setZero();
    }
  }
  state_ += gain * innovation;
  // Joseph form, (I - K H) P (I - K H)^T + K R K^T, which stays symmetric positive
  // semi-definite under rounding; evaluated as M = P - K (H P), M - (M H^T) K^T + K R K^T to
  // skip the n x n x n products.
  const AugmentedMatrix left = covariance_ - gain * selected_covariance;
  const AugmentedMatrix updated =
      left - (left * selection.transpose()) * gain.transpose() + gain * noise * gain.transpose();
  covariance_ = 0.5 * (updated + updated.transpose());
  keep_traction_bounds();
  return GroupOutcome::applied;
}

bool Ekf::estimate_is_finite() const noexcept {
  return state_.allFinite() && covariance_.allFinite();
}

}  // namespace furrow::ekf
