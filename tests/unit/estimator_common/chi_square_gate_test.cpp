// Gate thresholds are chi-square quantiles; the gate accepts at and below its threshold.

#include "furrow/estimators/chi_square_gate.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace furrow::estimators {
namespace {

TEST(ChiSquareGate, QuantilesMatchStandardTables) {
  // Values from standard chi-square tables, given to 3 decimals.
  EXPECT_NEAR(chi_square_quantile(1, 0.95), 3.841, 1e-3);
  EXPECT_NEAR(chi_square_quantile(2, 0.95), 5.991, 1e-3);
  EXPECT_NEAR(chi_square_quantile(1, 0.999), 10.828, 1e-3);
  EXPECT_NEAR(chi_square_quantile(4, 0.999), 18.467, 1e-3);
  EXPECT_NEAR(chi_square_quantile(4, 0.99), 13.277, 1e-3);
}

TEST(ChiSquareGate, AcceptsUpToItsThresholdAndRejectsBeyond) {
  const InnovationGate gate(4, 0.999);
  EXPECT_TRUE(gate.accepts(gate.threshold()));
  EXPECT_TRUE(gate.accepts(4.0));
  EXPECT_FALSE(gate.accepts(18.5));
  EXPECT_TRUE(InnovationGate{}.accepts(1e300));
}

TEST(ChiSquareGate, RefusesAProbabilityOfOne) {
  EXPECT_THROW((void)chi_square_quantile(4, 1.0), std::exception);
}

}  // namespace
}  // namespace furrow::estimators
