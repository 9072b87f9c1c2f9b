// Rk4Integrator and InputRateDynamics: AutoDiff sensitivities agree with central finite
// differences of the very same discrete map.

#include <gtest/gtest.h>

#include <cmath>

#include "furrow/ocp/input_rate_dynamics.hpp"
#include "furrow/ocp/rk4_integrator.hpp"
#include "furrow/ocp/vehicle_kinematics.hpp"

namespace furrow::ocp {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// Central differences of a smooth map have truncation error ~ h^2 |F'''| / 6 and rounding error
// ~ eps |F| / h; h = 1e-5 on O(1)..O(10) values gives ~1e-10 absolute. The stated tolerance is
// 1e-6 relative to max(1, |entry|), which leaves a wide margin and still catches any wrong term.
constexpr double kStep = 1e-5;
constexpr double kRelativeTolerance = 1e-6;

template <class Map>
MatrixXd central_difference(Map map, const VectorXd& at, int output_size) {
  MatrixXd jacobian(output_size, at.size());
  for (Eigen::Index j = 0; j < at.size(); ++j) {
    VectorXd plus = at;
    VectorXd minus = at;
    plus(j) += kStep;
    minus(j) -= kStep;
    jacobian.col(j) = (map(plus) - map(minus)) / (2.0 * kStep);
  }
  return jacobian;
}

void expect_close(const MatrixXd& actual, const MatrixXd& expected, const char* what) {
  ASSERT_EQ(actual.rows(), expected.rows()) << what;
  ASSERT_EQ(actual.cols(), expected.cols()) << what;
  for (Eigen::Index i = 0; i < actual.rows(); ++i) {
    for (Eigen::Index j = 0; j < actual.cols(); ++j) {
      const double scale = std::max(1.0, std::abs(expected(i, j)));
      EXPECT_NEAR(actual(i, j), expected(i, j), kRelativeTolerance * scale)
          << what << "(" << i << ", " << j << ")";
    }
  }
}

// A turning, accelerating state with partial traction: every term of eq. (1) is active.
VectorXd sample_state() {
  VectorXd x(7);
  x << 3.0, -1.5, 0.4, 0.9, -2.6, 0.15, 0.8;
  return x;
}
VectorXd sample_input() {
  VectorXd u(3);
  u << 0.3, -0.2, 70.0;
  return u;
}
VectorXd sample_parameters() {
  VectorXd p(4);
  p << 0.9, 0.8, 0.85, 0.1;
  return p;
}

class Rk4Sensitivities : public ::testing::TestWithParam<int> {};

TEST_P(Rk4Sensitivities, MatchCentralFiniteDifferencesInStateInputAndParameters) {
  const int steps = GetParam();
  Rk4Integrator<VehicleKinematics> integrator(VehicleKinematics{}, 0.2, steps,
                                              ParameterSensitivity::compute);
  const VectorXd x = sample_state();
  const VectorXd u = sample_input();
  const VectorXd p = sample_parameters();
  VectorXd x_next(7);
  MatrixXd A(7, 7), B(7, 3), P(7, 4);
  integrator.linearize(x, u, p, x_next, A, B, P);

  auto simulate = [&](const VectorXd& xs, const VectorXd& us, const VectorXd& ps) {
    VectorXd out(7);
    integrator.simulate(xs, us, ps, out);
    return out;
  };
  VectorXd simulated = simulate(x, u, p);
  EXPECT_LT((simulated - x_next).lpNorm<Eigen::Infinity>(), 1e-14)
      << "linearize() and simulate() must integrate the same map";
  expect_close(A, central_difference([&](const VectorXd& v) { return simulate(v, u, p); }, x, 7),
               "A");
  expect_close(B, central_difference([&](const VectorXd& v) { return simulate(x, v, p); }, u, 7),
               "B");
  expect_close(P, central_difference([&](const VectorXd& v) { return simulate(x, u, v); }, p, 7),
               "P");
}

INSTANTIATE_TEST_SUITE_P(StepsPerInterval, Rk4Sensitivities, ::testing::Values(1, 2, 4));

TEST(Rk4Integrator, ConvergesAtFourthOrderOnTheVehicleModel) {
  // Error against a 256-step solution falls by ~2^4 = 16 per halving of the step; accept > 12.
  const VectorXd x = sample_state();
  const VectorXd u = sample_input();
  const VectorXd p = sample_parameters();
  auto endpoint = [&](int steps) {
    Rk4Integrator<VehicleKinematics> integrator(VehicleKinematics{}, 1.0, steps);
    VectorXd out(7);
    integrator.simulate(x, u, p, out);
    return out;
  };
  const VectorXd reference = endpoint(256);
  const double coarse = (endpoint(2) - reference).norm();
  const double fine = (endpoint(4) - reference).norm();
  EXPECT_GT(coarse / fine, 12.0);
  EXPECT_LT(coarse / fine, 20.0);
}

TEST(Rk4Integrator, SkipsParameterSensitivityWhenNotAsked) {
  Rk4Integrator<VehicleKinematics> integrator(VehicleKinematics{}, 0.2, 2);
  EXPECT_FALSE(integrator.computes_parameter_sensitivity());
  VectorXd x_next(7);
  MatrixXd A(7, 7), B(7, 3), P = MatrixXd::Constant(7, 4, 42.0);
  integrator.linearize(sample_state(), sample_input(), sample_parameters(), x_next, A, B, P);
  EXPECT_EQ(P, MatrixXd::Constant(7, 4, 42.0));
}

TEST(Rk4Integrator, RejectsANonPositiveIntervalAndStepCount) {
  EXPECT_THROW(Rk4Integrator<VehicleKinematics>(VehicleKinematics{}, 0.0, 1),
               std::invalid_argument);
  EXPECT_THROW(Rk4Integrator<VehicleKinematics>(VehicleKinematics{}, 0.2, 0),
               std::invalid_argument);
}

TEST(InputRateDynamics, AppliesPreviousInputPlusRateAndMatchesFiniteDifferences) {
  Rk4Integrator<VehicleKinematics> integrator(VehicleKinematics{}, 0.2, 2,
                                              ParameterSensitivity::compute);
  InputRateDynamics dynamics(integrator);
  ASSERT_EQ(dynamics.state_size(), 10);
  ASSERT_EQ(dynamics.input_size(), 3);
  VectorXd z(10);
  z << sample_state(), sample_input();
  VectorXd du(3);
  du << 0.05, -0.03, 4.0;
  const VectorXd p = sample_parameters();

  VectorXd z_next(10);
  MatrixXd A(10, 10), B(10, 3), P(10, 4);
  dynamics.linearize(z, du, p, z_next, A, B, P);

  VectorXd expected_x(7);
  integrator.simulate(sample_state(), VectorXd(sample_input() + du), p, expected_x);
  EXPECT_LT((z_next.head(7) - expected_x).lpNorm<Eigen::Infinity>(), 1e-14);
  EXPECT_LT((z_next.tail(3) - (sample_input() + du)).lpNorm<Eigen::Infinity>(), 1e-14);

  auto simulate = [&](const VectorXd& zs, const VectorXd& dus, const VectorXd& ps) {
    VectorXd out(10);
    dynamics.simulate(zs, dus, ps, out);
    return out;
  };
  expect_close(A, central_difference([&](const VectorXd& v) { return simulate(v, du, p); }, z, 10),
               "A");
  expect_close(B, central_difference([&](const VectorXd& v) { return simulate(z, v, p); }, du, 10),
               "B");
  expect_close(P, central_difference([&](const VectorXd& v) { return simulate(z, du, v); }, p, 10),
               "P");
}

}  // namespace
}  // namespace furrow::ocp
