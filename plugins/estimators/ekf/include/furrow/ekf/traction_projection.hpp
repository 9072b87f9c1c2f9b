#pragma once
// Keeps the EKF's traction states inside their bounds by estimate projection (Simon and Chia,
// "Kalman filtering with state equality constraints", 2002, applied to the active set of the box
// constraints): the estimate is moved to the nearest point of the bounds in the metric of the
// covariance's inverse, z' = z - P A' (A P A')^-1 (A z - b) with A selecting the coefficients out
// of bounds and b their bounds. The states correlated with a clamped coefficient (the headings
// with kappa, the positions with mu) move with it, as a perfect measurement of the bound would
// move them. The covariance is left as it is, so the filter can leave the bound as soon as the
// data say so. A last hard clamp guarantees the bounds whatever the rounding.

#include "furrow/ekf/discrete_model.hpp"

namespace furrow::ekf {

/// Projects z's mu, kappa, eta into [lower, upper] (lower < upper); true when any was outside.
/// Allocation-free.
bool project_traction(AugmentedVector& z, const AugmentedMatrix& covariance, double lower,
                      double upper) noexcept;

}  // namespace furrow::ekf
