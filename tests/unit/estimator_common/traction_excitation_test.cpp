// The estimators' shared excitation rule (traction_excitation.hpp): squares of speed and yaw rate
// per unit traction against their references, saturated at 1, zero without GNSS.

#include "furrow/estimators/traction_excitation.hpp"

#include <gtest/gtest.h>

namespace furrow::estimators {
namespace {

// L^t = 1.4 m, L^i = 1.3 m (the default vehicle).
const TractionExcitation kRule(0.3, 0.1, model::VehicleConstants{});

TEST(TractionExcitation, GrowsWithTheSquareOfSpeedAndSteeringAndSaturatesAtOne) {
  const Excitation slow = kRule.of(0.15, 0.0, 0.0, true);
  EXPECT_DOUBLE_EQ(slow.position, 1.0);
  EXPECT_DOUBLE_EQ(slow.heading, 0.25);  // (0.15 / 0.3)^2
  EXPECT_DOUBLE_EQ(slow.mu, 0.25);
  EXPECT_DOUBLE_EQ(slow.kappa, 0.0);  // no steering: a straight
  EXPECT_DOUBLE_EQ(slow.eta, 0.0);
  // 1 m/s at 0.07 rad: yaw rate per unit kappa 0.05 rad/s, half the reference.
  const Excitation curve = kRule.of(1.0, 0.07, -0.065, true);
  EXPECT_DOUBLE_EQ(curve.mu, 1.0);
  EXPECT_NEAR(curve.kappa, 0.25, 1e-12);
  EXPECT_NEAR(curve.eta, 0.25, 1e-12);
  EXPECT_DOUBLE_EQ(kRule.of(1.0, 0.5, 0.5, true).kappa, 1.0);
}

TEST(TractionExcitation, NothingIsExcitedWithoutGnssOrWhenReversing) {
  const Excitation dropout = kRule.of(1.0, 0.3, 0.3, false);
  EXPECT_EQ(dropout.position + dropout.heading + dropout.mu + dropout.kappa + dropout.eta, 0.0);
  EXPECT_EQ(kRule.of(-1.0, 0.3, 0.3, true).kappa, 0.0);  // ground speed clamped at 0
}

TEST(TractionExcitation, BlendsAVarianceBetweenHeldAndFull) {
  EXPECT_DOUBLE_EQ(TractionExcitation::blend(1e-6, 1e-2, 0.0), 1e-6);
  EXPECT_DOUBLE_EQ(TractionExcitation::blend(1e-6, 1e-2, 1.0), 1e-2);
  EXPECT_DOUBLE_EQ(TractionExcitation::blend(0.0, 1.0, 0.3), 0.3);
}

}  // namespace
}  // namespace furrow::estimators
