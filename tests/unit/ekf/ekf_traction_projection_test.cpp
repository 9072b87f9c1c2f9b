// project_traction (docs/ekf.md "Traction"): an estimate outside the bounds goes to the bound,
// the states correlated with it move as the covariance says, and one inside is left alone.

#include <gtest/gtest.h>

#include "furrow/ekf/traction_projection.hpp"

namespace furrow::ekf {
namespace {

AugmentedMatrix correlated_covariance() {
  AugmentedMatrix covariance = AugmentedMatrix::Identity() * 0.01;
  // psi^t and kappa: covariance 0.002 with kappa's variance 0.004.
  covariance(augmented::kappa, augmented::kappa) = 0.004;
  covariance(model::state::psit, augmented::kappa) = 0.002;
  covariance(augmented::kappa, model::state::psit) = 0.002;
  return covariance;
}

TEST(EkfTractionProjection, MovesAnEstimateAboveTheBoundToItAndItsCorrelatedStateWithIt) {
  AugmentedVector z = AugmentedVector::Zero();
  z.tail<kTractionSize>() << 0.8, 1.04, 0.9;
  EXPECT_TRUE(project_traction(z, correlated_covariance(), 0.1, 1.0));
  EXPECT_DOUBLE_EQ(z(augmented::kappa), 1.0);
  // psi^t moves by P(psi, kappa) / P(kappa, kappa) x the violation: 0.5 x -0.04.
  EXPECT_NEAR(z(model::state::psit), -0.02, 1e-15);
  EXPECT_DOUBLE_EQ(z(augmented::mu), 0.8);
  EXPECT_DOUBLE_EQ(z(augmented::eta), 0.9);
}

TEST(EkfTractionProjection, KeepsTheLowerBoundAndLeavesAnEstimateInsideAlone) {
  AugmentedVector z = AugmentedVector::Zero();
  z.tail<kTractionSize>() << 0.05, 0.5, 0.5;
  EXPECT_TRUE(project_traction(z, correlated_covariance(), 0.1, 1.0));
  EXPECT_DOUBLE_EQ(z(augmented::mu), 0.1);
  const AugmentedVector inside = z;
  EXPECT_FALSE(project_traction(z, correlated_covariance(), 0.1, 1.0));
  EXPECT_EQ(z, inside);
}

TEST(EkfTractionProjection, ClampsWhenTheCovarianceBlockIsSingular) {
  AugmentedVector z = AugmentedVector::Zero();
  z.tail<kTractionSize>() << 1.2, 1.0, -0.3;
  EXPECT_TRUE(project_traction(z, AugmentedMatrix::Zero(), 0.1, 1.0));
  EXPECT_EQ(z.tail<kTractionSize>(), Eigen::Vector3d(1.0, 1.0, 0.1));
  EXPECT_EQ(z.head<model::kStateSize>(), model::StateVector::Zero());
}

}  // namespace
}  // namespace furrow::ekf
