// kkt_residual, the yardstick every backend is held against, measures what it claims.

#include <gtest/gtest.h>

#include <limits>

#include "furrow/ocp/qp_solver.hpp"
#include "qp_test_problems.hpp"

namespace furrow::ocp {
namespace {

class KktResidualOfASolvedQp : public ::testing::Test {
 protected:
  void SetUp() override {
    qp_ = testing::random_qp({6, 4, 2}, 11);
    auto solver = make_qp_solver("riccati_ipm");
    solver->setup(qp_.dims, {});
    solution_ = OcpQpSolution(qp_.dims);
    ASSERT_EQ(solver->solve(qp_, solution_).status, QpStatus::converged);
    ASSERT_LE(kkt_residual(qp_, solution_), 1e-8);
  }
  OcpQp qp_;
  OcpQpSolution solution_;
};

TEST_F(KktResidualOfASolvedQp, SeesADynamicsDefectAsLargeAsItIs) {
  solution_.x[6][1] += 1e-3;
  const KktResiduals parts = kkt_residuals(qp_, solution_);
  // x_N enters only x_N = A_5 x_5 + ..., with coefficient -1: the defect is the perturbation.
  EXPECT_NEAR(parts.dynamics, 1e-3, 1e-8);
  EXPECT_GE(kkt_residual(qp_, solution_), 1e-3 - 1e-8);
}

TEST_F(KktResidualOfASolvedQp, SeesAWrongMultiplierInStationarity) {
  solution_.pi[2][0] += 0.25;
  // pi_2 enters the stationarity of x_3 with coefficient -1, so the residual is >= 0.25.
  EXPECT_GE(kkt_residuals(qp_, solution_).stationarity, 0.25 - 1e-8);
}

TEST_F(KktResidualOfASolvedQp, SeesBoundViolationNegativeMultipliersAndMissedComplementarity) {
  OcpQpSolution s = solution_;
  s.u[1][0] = qp_.u_upper[1][0] + 0.1;
  EXPECT_NEAR(kkt_residuals(qp_, s).bounds, 0.1, 1e-12);
  s = solution_;
  s.lam_u_lower[2][1] = -0.3;
  EXPECT_NEAR(kkt_residuals(qp_, s).dual_sign, 0.3, 1e-12);
  s = solution_;
  s.lam_u_lower[2][1] += 0.5;  // A positive multiplier on a bound the solution does not touch.
  EXPECT_GE(kkt_residuals(qp_, s).complementarity, 0.5 * (s.u[2][1] - qp_.u_lower[2][1]) - 1e-8);
}

TEST_F(KktResidualOfASolvedQp, PropagatesNanAndRejectsWrongSizes) {
  OcpQpSolution s = solution_;
  s.u[0][0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(std::isnan(kkt_residual(qp_, s)));
  s = solution_;
  s.x.pop_back();
  EXPECT_EQ(kkt_residual(qp_, s), kInfinity);
}

TEST_F(KktResidualOfASolvedQp, IgnoresStateBoundsOfAFixedInitialState) {
  qp_.x_upper[0].setConstant(qp_.initial_state.minCoeff() - 1.0);
  EXPECT_LE(kkt_residual(qp_, solution_), 1e-8);
  EXPECT_TRUE(check_qp_data(qp_, qp_.dims).ok());
}

}  // namespace
}  // namespace furrow::ocp
