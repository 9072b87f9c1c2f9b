// The exact discretisation of the ISL's linear model: closed form against the matrix
// exponential of the augmented [A B; 0 0], and the continuous model's structure.

#include "furrow/lmpc/linear_model.hpp"

#include <gtest/gtest.h>

#include <unsupported/Eigen/MatrixFunctions>

namespace furrow::lmpc {
namespace {

constexpr int kN = kLinearStateSize;
constexpr int kM = kVirtualInputSize;

/// exp([A B; 0 0] h) = [A_d B_d; 0 I] for a zero-order hold.
DiscreteLinearModel by_matrix_exponential(double tau_s, double period_s) {
  const ContinuousLinearModel c = continuous_linear_model(tau_s);
  Eigen::Matrix<double, kN + kM, kN + kM> augmented =
      Eigen::Matrix<double, kN + kM, kN + kM>::Zero();
  augmented.topLeftCorner<kN, kN>() = c.A * period_s;
  augmented.topRightCorner<kN, kM>() = c.B * period_s;
  const Eigen::Matrix<double, kN + kM, kN + kM> e = augmented.exp();
  DiscreteLinearModel d;
  d.A = e.topLeftCorner<kN, kN>();
  d.B = e.topRightCorner<kN, kM>();
  return d;
}

TEST(LinearModel, ContinuousModelIsThePapersFourLaggedDoubleIntegrators) {
  const ContinuousLinearModel m = continuous_linear_model(2.05);
  LinearState state;
  state << 1, 2, 3, 4, 5, 6, 7, 8;
  VirtualInput input;
  input << 0.1, 0.2, 0.3, 0.4;
  const LinearState rate = m.A * state + m.B * input;
  EXPECT_DOUBLE_EQ(rate(z::xt), 3.0);
  EXPECT_DOUBLE_EQ(rate(z::yt), 4.0);
  EXPECT_DOUBLE_EQ(rate(z::vxt), -3.0 / 2.05 + 0.1);
  EXPECT_DOUBLE_EQ(rate(z::vyt), -4.0 / 2.05 + 0.2);
  EXPECT_DOUBLE_EQ(rate(z::xi), 7.0);
  EXPECT_DOUBLE_EQ(rate(z::yi), 8.0);
  EXPECT_DOUBLE_EQ(rate(z::vxi), -7.0 / 2.05 + 0.3);
  EXPECT_DOUBLE_EQ(rate(z::vyi), -8.0 / 2.05 + 0.4);
  const Eigen::Vector4d outputs = m.C * state;
  EXPECT_EQ(outputs, Eigen::Vector4d(1, 2, 5, 6));
}

TEST(LinearModel, ClosedFormDiscretisationEqualsTheMatrixExponential) {
  // Entries are O(1); the Pade-based exponential is accurate to a few ulp at this norm, so
  // 1e-13 absolute leaves margin and still catches any wrong term (they are >= 1e-3).
  for (const double tau_s : {2.05, 0.5, 10.0}) {
    for (const double period_s : {0.2, 0.01, 1.0}) {
      const DiscreteLinearModel closed = discretise_exactly(tau_s, period_s);
      const DiscreteLinearModel reference = by_matrix_exponential(tau_s, period_s);
      EXPECT_LT((closed.A - reference.A).cwiseAbs().maxCoeff(), 1e-13)
          << "tau " << tau_s << " h " << period_s;
      EXPECT_LT((closed.B - reference.B).cwiseAbs().maxCoeff(), 1e-13)
          << "tau " << tau_s << " h " << period_s;
    }
  }
}

TEST(LinearModel, DiscretisationAtThePapersPeriodHasTheExpectedNumbers) {
  // tau = 2.05 s, h = 0.2 s: e = exp(-0.2/2.05) = 0.9070470...
  const DiscreteLinearModel d = discretise_exactly(2.05, 0.2);
  const double e = std::exp(-0.2 / 2.05);
  EXPECT_NEAR(d.A(z::vxt, z::vxt), 0.9070470, 1e-7);
  EXPECT_DOUBLE_EQ(d.A(z::vxt, z::vxt), e);
  EXPECT_NEAR(d.A(z::xt, z::vxt), 2.05 * (1 - e), 1e-15);
  // Close to the drag-free h^2/2 = 0.02 and h = 0.2, less the drag's h^3/(6 tau), h^2/(2 tau).
  EXPECT_NEAR(d.B(z::xt, 0), 0.0193652, 1e-7);
  EXPECT_NEAR(d.B(z::vxt, 0), 0.1905536, 1e-7);
  // No coupling between axes.
  EXPECT_EQ(d.B(z::xt, 1), 0.0);
  EXPECT_EQ(d.A(z::xt, z::vyt), 0.0);
}

}  // namespace
}  // namespace furrow::lmpc
