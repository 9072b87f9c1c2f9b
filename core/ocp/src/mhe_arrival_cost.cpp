#include "furrow/ocp/mhe_arrival_cost.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace furrow::ocp {

MheArrivalCost::MheArrivalCost(int state_size, int input_size, int output_size,
                               MheArrivalCostOptions options)
    : nz_(state_size),
      nw_(input_size),
      options_(std::move(options)),
      ldlt_(state_size),
      llt_(state_size),
      eigen_(state_size) {
  if (state_size < 1 || input_size < 0 || output_size < 0) {
    throw std::invalid_argument("MheArrivalCost: sizes must be nz >= 1, nw >= 0, ny >= 0");
  }
  if (options_.process_noise_covariance.rows() != nz_ ||
      options_.process_noise_covariance.cols() != nz_) {
    throw std::invalid_argument("MheArrivalCost: process_noise_covariance must be " +
                                std::to_string(nz_) + " x " + std::to_string(nz_));
  }
  if (options_.missing_input_variance.size() != nw_ ||
      !(options_.missing_input_variance.array() > 0.0).all()) {
    throw std::invalid_argument("MheArrivalCost: missing_input_variance must hold " +
                                std::to_string(nw_) + " positive entries");
  }
  if (!(options_.min_variance > 0.0) || !(options_.max_variance >= options_.min_variance) ||
      !std::isfinite(options_.max_variance)) {
    throw std::invalid_argument(
        "MheArrivalCost: variance bounds must satisfy 0 < min_variance <= max_variance < inf");
  }
  state_ = Eigen::VectorXd::Zero(nz_);
  weight_ = Eigen::MatrixXd::Zero(nz_, nz_);
  covariance_ = Eigen::MatrixXd::Zero(nz_, nz_);
  info_ = Eigen::MatrixXd::Zero(nz_, nz_);
  info_vector_ = Eigen::VectorXd::Zero(nz_);
  filtered_ = Eigen::VectorXd::Zero(nz_);
  weighted_output_ = Eigen::VectorXd::Zero(output_size);
  input_step_ = Eigen::VectorXd::Zero(nw_);
  input_variance_ = Eigen::VectorXd::Zero(nw_);
  next_mean_ = Eigen::VectorXd::Zero(nz_);
  difference_ = Eigen::VectorXd::Zero(nz_);
  identity_ = Eigen::MatrixXd::Identity(nz_, nz_);
  filtered_covariance_ = Eigen::MatrixXd::Zero(nz_, nz_);
  product_ = Eigen::MatrixXd::Zero(nz_, nz_);
  input_product_ = Eigen::MatrixXd::Zero(nz_, nw_);
  next_covariance_ = Eigen::MatrixXd::Zero(nz_, nz_);
  next_weight_ = Eigen::MatrixXd::Zero(nz_, nz_);
  clamped_inverse_ = Eigen::VectorXd::Zero(nz_);
}

void MheArrivalCost::reset(const Eigen::Ref<const Eigen::VectorXd>& state,
                           const Eigen::Ref<const Eigen::MatrixXd>& weight) noexcept {
  state_ = state;
  weight_ = weight;
  ldlt_.compute(weight_);
  if (ldlt_.info() == Eigen::Success && ldlt_.isPositive()) {
    covariance_ = ldlt_.solve(identity_);
  } else {
    covariance_.setZero();
  }
}

void MheArrivalCost::set_process_noise_variance(
    const Eigen::Ref<const Eigen::VectorXd>& variance) noexcept {
  options_.process_noise_covariance.setZero();
  options_.process_noise_covariance.diagonal() = variance.cwiseMax(0.0);
}

void MheArrivalCost::anchor(int index, double value, double variance) noexcept {
  if (index < 0 || index >= nz_ || !(variance > 0.0) || !std::isfinite(variance) ||
      !std::isfinite(value)) {
    return;
  }
  // The other components' marginal information is the Schur complement W_rr - W_ri W_ir / W_ii.
  const double pivot = weight_(index, index);
  if (pivot > 0.0) {
    for (int j = 0; j < nz_; ++j) {
      if (j == index) continue;
      for (int k = 0; k < nz_; ++k) {
        if (k != index) weight_(j, k) -= weight_(j, index) * weight_(index, k) / pivot;
      }
    }
  }
  weight_.row(index).setZero();
  weight_.col(index).setZero();
  weight_(index, index) = 1.0 / variance;
  covariance_.row(index).setZero();
  covariance_.col(index).setZero();
  covariance_(index, index) = variance;
  state_(index) = value;
}

double MheArrivalCost::value(const Eigen::Ref<const Eigen::VectorXd>& z) const noexcept {
  double total = 0.0;
  for (int i = 0; i < nz_; ++i) {
    for (int j = 0; j < nz_; ++j) total += (z(i) - state_(i)) * weight_(i, j) * (z(j) - state_(j));
  }
  return total;
}

ArrivalUpdateStatus MheArrivalCost::update(
    const Eigen::Ref<const Eigen::MatrixXd>& output_map,
    const Eigen::Ref<const Eigen::VectorXd>& output,
    const Eigen::Ref<const Eigen::VectorXd>& output_weight,
    const Eigen::Ref<const Eigen::VectorXd>& input_measurement,
    const Eigen::Ref<const Eigen::VectorXd>& input_weight,
    const Eigen::Ref<const Eigen::VectorXd>& state_linearization,
    const Eigen::Ref<const Eigen::VectorXd>& input_linearization,
    const Eigen::Ref<const Eigen::VectorXd>& next_state, const Eigen::Ref<const Eigen::MatrixXd>& A,
    const Eigen::Ref<const Eigen::MatrixXd>& B,
    const Eigen::Ref<const Eigen::VectorXd>& state_lower,
    const Eigen::Ref<const Eigen::VectorXd>& state_upper) noexcept {
  // Measurement update in information form: Pi+ = Pi + C'W C, Pi+ z_f = Pi z_bar + C'W y.
  info_ = weight_;
  info_vector_.noalias() = weight_ * state_;
  const int ny = static_cast<int>(output.size());
  for (int r = 0; r < ny; ++r) {
    const double w = output_weight(r);
    if (!(w > 0.0)) continue;
    for (int i = 0; i < nz_; ++i) {
      const double ci = output_map(r, i);
      if (ci == 0.0) continue;
      info_vector_(i) += ci * w * output(r);
      for (int j = 0; j < nz_; ++j) info_(i, j) += ci * w * output_map(r, j);
    }
  }
  ldlt_.compute(info_);
  if (ldlt_.info() != Eigen::Success) return ArrivalUpdateStatus::kept_previous;
  filtered_covariance_ = ldlt_.solve(identity_);
  filtered_ = ldlt_.solve(info_vector_);

  // Prediction through the linearised interval.
  for (int i = 0; i < nw_; ++i) {
    const bool measured = input_weight(i) > 0.0;
    input_step_(i) = measured ? input_measurement(i) - input_linearization(i) : 0.0;
    input_variance_(i) = measured ? 1.0 / input_weight(i) : options_.missing_input_variance(i);
  }
  difference_ = filtered_ - state_linearization;
  next_mean_ = next_state;
  next_mean_.noalias() += A * difference_;
  next_mean_.noalias() += B * input_step_;
  // Coefficient-wise (lazy) products: for these sizes the blocked product costs more.
  product_.noalias() = A.lazyProduct(filtered_covariance_);
  next_covariance_.noalias() = product_.lazyProduct(A.transpose());
  input_product_.noalias() = B * input_variance_.asDiagonal();
  next_covariance_.noalias() += input_product_.lazyProduct(B.transpose());
  next_covariance_ += options_.process_noise_covariance;
  for (int i = 0; i < nz_; ++i) {
    for (int j = i + 1; j < nz_; ++j) {
      const double mean = 0.5 * (next_covariance_(i, j) + next_covariance_(j, i));
      next_covariance_(i, j) = mean;
      next_covariance_(j, i) = mean;
    }
  }
  if (!next_covariance_.allFinite() || !next_mean_.allFinite()) {
    return ArrivalUpdateStatus::kept_previous;
  }

  // Bounded inverse: clamp the eigenvalues of the covariance. A successful Cholesky factor
  // proves it positive definite, and then lambda_max <= trace(S) and lambda_min >=
  // 1 / trace(S^-1): when both traces lie within the bounds no clamp can act and the factor's
  // inverse is the clamped one (to round-off), without the eigendecomposition.
  llt_.compute(next_covariance_);
  if (llt_.info() == Eigen::Success && next_covariance_.trace() <= options_.max_variance) {
    next_weight_ = llt_.solve(identity_);
    if (next_weight_.allFinite() && next_weight_.trace() * options_.min_variance <= 1.0) {
      for (int i = 0; i < nz_; ++i) {
        for (int j = i + 1; j < nz_; ++j) {
          const double mean = 0.5 * (next_weight_(i, j) + next_weight_(j, i));
          next_weight_(i, j) = mean;
          next_weight_(j, i) = mean;
        }
      }
      covariance_ = next_covariance_;
      weight_ = next_weight_;
      for (int i = 0; i < nz_; ++i) {
        state_(i) = std::clamp(next_mean_(i), state_lower(i), state_upper(i));
      }
      return ArrivalUpdateStatus::updated;
    }
  }
  eigen_.compute(next_covariance_);
  if (eigen_.info() != Eigen::Success) return ArrivalUpdateStatus::kept_previous;
  for (int i = 0; i < nz_; ++i) {
    const double lambda =
        std::clamp(eigen_.eigenvalues()(i), options_.min_variance, options_.max_variance);
    clamped_inverse_(i) = 1.0 / lambda;
  }
  product_.noalias() = eigen_.eigenvectors() * clamped_inverse_.asDiagonal();
  next_weight_.noalias() = product_.lazyProduct(eigen_.eigenvectors().transpose());
  for (int i = 0; i < nz_; ++i) clamped_inverse_(i) = 1.0 / clamped_inverse_(i);
  product_.noalias() = eigen_.eigenvectors() * clamped_inverse_.asDiagonal();
  covariance_.noalias() = product_.lazyProduct(eigen_.eigenvectors().transpose());
  weight_ = next_weight_;
  for (int i = 0; i < nz_; ++i) {
    state_(i) = std::clamp(next_mean_(i), state_lower(i), state_upper(i));
  }
  return ArrivalUpdateStatus::updated;
}

}  // namespace furrow::ocp
