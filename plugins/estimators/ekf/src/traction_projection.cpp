#include "furrow/ekf/traction_projection.hpp"

#include <Eigen/Cholesky>
#include <algorithm>

namespace furrow::ekf {

namespace {
/// One projection onto the bounds of the coefficients currently outside them; false when none
/// is outside or their covariance block cannot be factorised.
bool project_active_set(AugmentedVector& z, const AugmentedMatrix& covariance, double lower,
                        double upper) noexcept {
  Eigen::Vector3d violation = Eigen::Vector3d::Zero();
  bool active[kTractionSize] = {false, false, false};
  bool any = false;
  for (int i = 0; i < kTractionSize; ++i) {
    const double value = z(augmented::mu + i);
    violation(i) = value - std::clamp(value, lower, upper);
    active[i] = violation(i) != 0.0;
    any = any || active[i];
  }
  if (!any) return false;
  // A P A' of the active coefficients; an inactive one gets an identity row and a zero right-hand
  // side, so it contributes nothing.
  Eigen::Matrix3d block = Eigen::Matrix3d::Identity();
  for (int r = 0; r < kTractionSize; ++r) {
    for (int c = 0; c < kTractionSize; ++c) {
      if (active[r] && active[c]) block(r, c) = covariance(augmented::mu + r, augmented::mu + c);
    }
  }
  const Eigen::LLT<Eigen::Matrix3d> factor(block);
  if (factor.info() != Eigen::Success) return false;
  const Eigen::Vector3d multiplier = factor.solve(violation);
  if (!multiplier.allFinite()) return false;
  z -= covariance.middleCols<kTractionSize>(augmented::mu) * multiplier;
  return true;
}
}  // namespace

bool project_traction(AugmentedVector& z, const AugmentedMatrix& covariance, double lower,
                      double upper) noexcept {
  bool projected = false;
  // Moving the active coefficients can push a correlated one out: at most one pass per
  // coefficient, then the clamp.
  for (int pass = 0; pass < kTractionSize; ++pass) {
    if (!project_active_set(z, covariance, lower, upper)) break;
    projected = true;
  }
  for (int i = 0; i < kTractionSize; ++i) {
    double& value = z(augmented::mu + i);
    const double clamped = std::clamp(value, lower, upper);
    projected = projected || clamped != value;
    value = clamped;
  }
  return projected;
}

}  // namespace furrow::ekf
