#pragma once
// The NMHE's outlier test of a GNSS fix (x^t, y^t, x^i, y^i) against the window's prediction of
// the newest node (the prepared recursion's mean and covariance from every other term of the
// window): NIS = r' S^-1 r with r = y - C z_pred and S = C P_pred C' + (sigma^2 + q^2) I, where
// q is the model's one-period error the window's exact dynamics leave out. A consistent fix
// passes with the configured probability (chi-square, 4 degrees of freedom). Setup validates;
// nis() allocates nothing.

#include <Eigen/Core>

#include "furrow/estimators/chi_square_gate.hpp"

namespace furrow::nmhe {

class GnssGate {
 public:
  /// A gate that accepts everything.
  GnssGate() = default;
  /// Throws std::domain_error for a probability outside (0, 1).
  GnssGate(double probability, double sigma_position_m, double model_error_m);

  /// NIS of `fix` against the augmented state `predicted` and its covariance (Gaussian units);
  /// +inf when S is not positive definite or anything is non-finite.
  double nis(const Eigen::Ref<const Eigen::Vector4d>& fix,
             const Eigen::Ref<const Eigen::VectorXd>& predicted,
             const Eigen::Ref<const Eigen::MatrixXd>& covariance) const noexcept;
  bool accepts(double nis) const noexcept { return gate_.accepts(nis); }
  double threshold() const noexcept { return gate_.threshold(); }

 private:
  estimators::InnovationGate gate_;
  double noise_variance_ = 0.0;
};

}  // namespace furrow::nmhe
