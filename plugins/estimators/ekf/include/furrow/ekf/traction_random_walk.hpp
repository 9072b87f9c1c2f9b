#pragma once
// The process noise of the EKF's traction states (mu, kappa, eta): a random walk whose
// variance per period is std^2 * period_s times the data's excitation of each coefficient
// (the estimators' shared rule, furrow/estimators/traction_excitation.hpp), so a coefficient
// the data do not show (kappa and eta on a straight, everything at rest or without GNSS) keeps
// what was learnt instead of diffusing towards a bound. The sustained steering the rule needs
// is an exponential mean of the prediction's steering input (the NMHE uses its window's mean).
//
// Below `excitation.hold_below` a coefficient is also held against the updates (held()): the
// filter treats it as a consider parameter (Schmidt-Kalman), its gain row is zero, so weak data
// biased by the actuators' errors (a steering sensor's offset on a straight reads as kappa)
// cannot pull it towards a bound. Its covariance with the other states still evolves, so the
// other estimates stay consistent with what is not known of it.

#include <Eigen/Core>

#include "furrow/ekf/discrete_model.hpp"
#include "furrow/ekf/ekf_options.hpp"
#include "furrow/estimators/traction_excitation.hpp"
#include "furrow/model/vehicle_constants.hpp"

namespace furrow::ekf {

class TractionRandomWalk {
 public:
  TractionRandomWalk(const EkfOptions& options, const model::VehicleConstants& vehicle) noexcept;

  /// Forgets the mean steering (a new start).
  void reset() noexcept;

  /// Updates the mean steering with `input` (held over the coming period) and returns the
  /// variances to add to mu, kappa, eta for the period ending at a measurement with (`gnss`) or
  /// without a fix, at the augmented estimate `z`.
  Eigen::Vector3d variance(const AugmentedVector& z, const model::InputVector& input,
                           bool gnss) noexcept;

  const estimators::Excitation& last_excitation() const noexcept { return last_; }
  /// mu, kappa, eta held (consider parameters) over the coming update.
  const bool* held() const noexcept { return held_; }

 private:
  estimators::TractionExcitation rule_;
  Eigen::Vector3d full_variance_;
  bool hold_unexcited_;
  double hold_below_;
  double mean_weight_;  ///< 1 - exp(-period / time constant): the mean's step per period.
  bool mean_started_ = false;
  double mean_delta_t_rad_ = 0.0;
  double mean_delta_i_rad_ = 0.0;
  estimators::Excitation last_;
  bool held_[kTractionSize] = {false, false, false};
};

}  // namespace furrow::ekf
