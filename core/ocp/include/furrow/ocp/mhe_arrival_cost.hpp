#pragma once
// The arrival cost ||z_0 - z_bar||^2_Pi of a moving horizon estimator and its update when the
// oldest node leaves the window: the EKF-style recursion of Kuhl et al. (2011) in information
// form, which for a linear model with Gaussian noise is exactly the Kalman filter's.
//
// At the node z_0 that leaves, with the linearisation z_1 ~ F0 + A (z_0 - z_lin) + B (w_0 - w_lin):
//   measurement update  Pi+   = Pi + C' W_y C,   z_f = Pi+^-1 (Pi z_bar + C' W_y y_0)
//   prediction          z_bar' = F0 + A (z_f - z_lin) + B (m_0 - w_lin)
//                       Sigma' = A Pi+^-1 A' + B Sigma_m B' + Q
// where m_0, Sigma_m = diag(1 / W_m) are the interval's input measurement and its covariance,
// and Q (the process-noise covariance, D_update^-1 in the paper) models what the window
// itself leaves out: parameters drift and the model is imperfect. Sigma' >= Q keeps Pi' <= Q^-1,
// so old information is forgotten and the cost stays bounded; to bound it from both sides
// whatever the data, the eigenvalues of Sigma' are clamped to [min_variance, max_variance]
// before it is inverted. z_bar' is clamped into the state bounds of the new first node.
// Sizes are fixed at construction; update() allocates nothing.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

namespace furrow::ocp {

struct MheArrivalCostOptions {
  /// nz x nz, symmetric positive semi-definite: added to the covariance at every update.
  Eigen::MatrixXd process_noise_covariance;
  /// nw: variance of an interval input whose measurement is missing (weight 0).
  Eigen::VectorXd missing_input_variance;
  double min_variance = 1e-12;
  double max_variance = 1e8;
};

enum class ArrivalUpdateStatus {
  updated = 0,
  kept_previous = 1,  ///< The new weight or state was not finite; the old ones stay.
};

class MheArrivalCost {
 public:
  /// Throws std::invalid_argument naming a size mismatch or a variance bound that is not
  /// 0 < min_variance <= max_variance.
  MheArrivalCost(int state_size, int input_size, int output_size, MheArrivalCostOptions options);

  /// z_bar = state, Pi = weight (nz, nz x nz; symmetric positive semi-definite).
  void reset(const Eigen::Ref<const Eigen::VectorXd>& state,
             const Eigen::Ref<const Eigen::MatrixXd>& weight) noexcept;

  /// One update as above. output_map C: ny x nz; output y0 / output_weight (diagonal of W_y): ny;
  /// input_measurement m_0 / input_weight (diagonal of W_m): nw, entries with weight <= 0 use
  /// w_lin and missing_input_variance; next_state F0 = F(z_lin, w_lin); A, B its sensitivities.
  ArrivalUpdateStatus update(const Eigen::Ref<const Eigen::MatrixXd>& output_map,
                             const Eigen::Ref<const Eigen::VectorXd>& output,
                             const Eigen::Ref<const Eigen::VectorXd>& output_weight,
                             const Eigen::Ref<const Eigen::VectorXd>& input_measurement,
                             const Eigen::Ref<const Eigen::VectorXd>& input_weight,
                             const Eigen::Ref<const Eigen::VectorXd>& state_linearization,
                             const Eigen::Ref<const Eigen::VectorXd>& input_linearization,
                             const Eigen::Ref<const Eigen::VectorXd>& next_state,
                             const Eigen::Ref<const Eigen::MatrixXd>& A,
                             const Eigen::Ref<const Eigen::MatrixXd>& B,
                             const Eigen::Ref<const Eigen::VectorXd>& state_lower,
                             const Eigen::Ref<const Eigen::VectorXd>& state_upper) noexcept;

  /// The process-noise covariance of the next updates becomes diag(variance) (nz entries, each
  /// >= 0): an estimator that forgets only what its data excites (docs/nmhe.md, "Arrival cost")
  /// sets it before every update. Allocates nothing.
  void set_process_noise_variance(const Eigen::Ref<const Eigen::VectorXd>& variance) noexcept;
  const Eigen::MatrixXd& process_noise_covariance() const noexcept {
    return options_.process_noise_covariance;
  }

  /// Replaces the prior's marginal of z_index by N(value, variance), uncorrelated with the
  /// rest (whose marginal is kept: the weight's Schur complement). An estimator uses it to hold
  /// what its window learnt of a quantity the data stops exciting. Allocates nothing; a
  /// non-positive or non-finite variance is ignored.
  void anchor(int index, double value, double variance) noexcept;

  const Eigen::VectorXd& state() const noexcept { return state_; }
  const Eigen::MatrixXd& weight() const noexcept { return weight_; }
  /// Covariance Pi^-1 after the last update (or reset()'s, when it was invertible).
  const Eigen::MatrixXd& covariance() const noexcept { return covariance_; }
  /// ||z - z_bar||^2_Pi.
  double value(const Eigen::Ref<const Eigen::VectorXd>& z) const noexcept;

 private:
  int nz_;
  int nw_;
  MheArrivalCostOptions options_;
  Eigen::VectorXd state_;
  Eigen::MatrixXd weight_;
  Eigen::MatrixXd covariance_;
  // Scratch.
  Eigen::MatrixXd info_;
  Eigen::VectorXd info_vector_;
  Eigen::VectorXd filtered_;
  Eigen::VectorXd weighted_output_;
  Eigen::VectorXd input_step_;
  Eigen::VectorXd input_variance_;
  Eigen::VectorXd next_mean_;
  Eigen::VectorXd difference_;
  Eigen::MatrixXd identity_;
  Eigen::MatrixXd filtered_covariance_;
  Eigen::MatrixXd product_;
  Eigen::MatrixXd input_product_;
  Eigen::MatrixXd next_covariance_;
  Eigen::MatrixXd next_weight_;
  Eigen::VectorXd clamped_inverse_;
  Eigen::LDLT<Eigen::MatrixXd> ldlt_;
  Eigen::LLT<Eigen::MatrixXd> llt_;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen_;
};

}  // namespace furrow::ocp
