#pragma once
// Mahalanobis innovation gate: accepts an innovation whose normalised squared size (NIS)
// lies below the chi-square quantile of the group's dimension at the configured probability.

#include <limits>

namespace furrow::estimators {

/// Inverse CDF of the chi-square distribution (Boost.Math). Setup only: may throw
/// std::domain_error for degrees_of_freedom < 1 or probability outside (0, 1).
double chi_square_quantile(int degrees_of_freedom, double probability);

class InnovationGate {
 public:
  /// A gate that accepts everything.
  InnovationGate() = default;
  /// Gate for a `dimension`-sized innovation that a consistent filter passes with `probability`.
  InnovationGate(int dimension, double probability);

  bool accepts(double nis) const noexcept { return nis <= threshold_; }
  double threshold() const noexcept { return threshold_; }

 private:
  double threshold_ = std::numeric_limits<double>::infinity();
};

}  // namespace furrow::estimators
