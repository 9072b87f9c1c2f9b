#include "furrow/ekf/traction_random_walk.hpp"

#include <cmath>

namespace furrow::ekf {

namespace {
double square(double value) noexcept {
  return value * value;
}
}  // namespace

TractionRandomWalk::TractionRandomWalk(const EkfOptions& options,
                                       const model::VehicleConstants& vehicle) noexcept
    : rule_(options.excitation_speed_mps, options.excitation_yaw_rate_rad_per_s, vehicle),
      full_variance_(square(options.process_mu_per_sqrt_s) * options.period_s,
                     square(options.process_kappa_per_sqrt_s) * options.period_s,
                     square(options.process_eta_per_sqrt_s) * options.period_s),
      hold_unexcited_(options.hold_unexcited),
      hold_below_(options.hold_below_excitation),
      mean_weight_(
          options.excitation_steering_time_constant_s > 0.0
              ? 1.0 - std::exp(-options.period_s / options.excitation_steering_time_constant_s)
              : 1.0) {}

void TractionRandomWalk::reset() noexcept {
  mean_started_ = false;
  mean_delta_t_rad_ = 0.0;
  mean_delta_i_rad_ = 0.0;
  last_ = estimators::Excitation{};
  for (bool& held : held_) held = false;
}

Eigen::Vector3d TractionRandomWalk::variance(const AugmentedVector& z,
                                             const model::InputVector& input, bool gnss) noexcept {
  const double delta_t = input(model::input::delta_t);
  const double delta_i = input(model::input::delta_i);
  // The first period starts the mean at its own steering rather than at 0.
  const double weight = mean_started_ ? mean_weight_ : 1.0;
  mean_delta_t_rad_ += weight * (delta_t - mean_delta_t_rad_);
  mean_delta_i_rad_ += weight * (delta_i - mean_delta_i_rad_);
  mean_started_ = true;
  if (!hold_unexcited_) {
    last_ = estimators::Excitation{};
    for (bool& held : held_) held = false;
    return full_variance_;
  }
  const double ground_mps = z(augmented::mu) * z(model::state::v);
  last_ = rule_.of(ground_mps, mean_delta_t_rad_, mean_delta_i_rad_, gnss);
  held_[0] = last_.mu < hold_below_;
  held_[1] = last_.kappa < hold_below_;
  held_[2] = last_.eta < hold_below_;
  // Hold variance 0: a weakly excited coefficient diffuses only as far as the data show it.
  return Eigen::Vector3d(last_.mu * full_variance_(0), last_.kappa * full_variance_(1),
                         last_.eta * full_variance_(2));
}

}  // namespace furrow::ekf
