// On a linear model the engine's MHE (free initial state, arrival cost updated every tick,
// measured inputs as decision variables, a constant parameter as an augmented state) gives the
// Kalman filter's estimate at the end of the window, and its arrival covariance is the KF's
// predicted covariance at the window's first node.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cstdio>
#include <random>
#include <vector>

#include "furrow/ocp/mhe_augmented_dynamics.hpp"
#include "furrow/ocp/mhe_rti_solver.hpp"
#include "furrow/ocp/qp_solver.hpp"
#include "furrow/ocp/rk4_integrator.hpp"

namespace furrow::ocp {
namespace {

/// A cart with an unknown constant force bias: p' = v, v' = u + b. RK4 of a linear ODE is an
/// exactly linear discrete map, so the KF below and the MHE see the same model.
struct BiasedCart {
  static constexpr int kStateSize = 2;
  static constexpr int kInputSize = 1;
  static constexpr int kParameterSize = 1;
  template <class Scalar>
  Eigen::Matrix<Scalar, 2, 1> operator()(const Eigen::Matrix<Scalar, 2, 1>& x,
                                         const Eigen::Matrix<Scalar, 1, 1>& u,
                                         const Eigen::Matrix<Scalar, 1, 1>& p) const {
    Eigen::Matrix<Scalar, 2, 1> xdot;
    xdot(0) = x(1);
    xdot(1) = u(0) + p(0);
    return xdot;
  }
};

struct KalmanFilter {
  Eigen::Vector3d mean;
  Eigen::Matrix3d covariance;
  void update(const Eigen::RowVector3d& C, double y, double variance) {
    const double s = (C * covariance * C.transpose())(0) + variance;
    const Eigen::Vector3d gain = covariance * C.transpose() / s;
    mean += gain * (y - (C * mean)(0));
    covariance = (Eigen::Matrix3d::Identity() - gain * C) * covariance;
  }
  void predict(const Eigen::Matrix3d& A, const Eigen::Vector3d& B, const Eigen::Vector3d& c,
               double u, double input_variance) {
    mean = A * mean + B * u + c;
    covariance = A * covariance * A.transpose() + B * input_variance * B.transpose();
  }
};

void run_comparison(const char* backend) {
  constexpr double kPeriod = 0.2;
  constexpr int kHorizon = 10;
  constexpr int kTicks = 60;
  constexpr double kSigmaPosition = 0.05;
  constexpr double kSigmaInput = 0.1;
  Rk4Integrator<BiasedCart> cart(BiasedCart{}, kPeriod, 2, ParameterSensitivity::compute);
  MheAugmentedDynamics dynamics(cart, {ParameterRole::constant});

  // The discrete model as the KF sees it, from the same integrator.
  Eigen::MatrixXd A(3, 3), B(3, 1), unused(3, 0);
  Eigen::VectorXd f0(3);
  dynamics.linearize(Eigen::Vector3d::Zero(), Eigen::VectorXd::Zero(1), Eigen::VectorXd(), f0, A, B,
                     unused);
  const Eigen::Vector3d affine = f0;  // F(0, 0) = 0 for this model.

  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(1, 3);
  C(0, 0) = 1.0;
  MheArrivalCostOptions arrival;
  arrival.process_noise_covariance = Eigen::MatrixXd::Zero(3, 3);
  arrival.missing_input_variance = Eigen::VectorXd::Constant(1, kSigmaInput * kSigmaInput);
  QpSolverOptions qp;
  qp.tolerance = 1e-11;
  MheRtiSolver mhe(dynamics, kHorizon, C, make_qp_solver(backend), qp, arrival);

  const Eigen::Vector3d prior_mean(0.3, -0.2, 0.0);
  const Eigen::Matrix3d prior_covariance = Eigen::Vector3d(0.5, 0.4, 0.3).asDiagonal();
  KalmanFilter kf{prior_mean, prior_covariance};
  mhe.initialize(prior_mean, Eigen::VectorXd::Zero(1), prior_mean, prior_covariance.inverse());
  ASSERT_TRUE(mhe.prepare().ready());

  std::mt19937_64 random(11);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::Vector3d truth(0.0, 0.5, 0.4);
  double previous_input_measurement = 0.0;
  double worst_state_gap = 0.0;
  double worst_covariance_gap = 0.0;
  double worst_prior_mean_gap = 0.0;
  int arrival_updates_checked = 0;
  std::vector<Eigen::Vector3d> predicted_mean;  // KF prediction to sample j, before y_j.
  std::vector<Eigen::Matrix3d> predicted_covariance;
  const Eigen::VectorXd position_weight =
      Eigen::VectorXd::Constant(1, std::pow(kSigmaPosition, -2));
  const Eigen::VectorXd input_weight = Eigen::VectorXd::Constant(1, std::pow(kSigmaInput, -2));
  for (int k = 0; k < kTicks; ++k) {
    if (k > 0) {
      // The interval (k-1, k] ran with a true input; its noisy measurement goes to both.
      const double true_input = std::sin(0.3 * k);
      const double measured_input = true_input + kSigmaInput * normal(random);
      truth = A * truth + B * true_input;
      kf.predict(A, B, affine, measured_input, kSigmaInput * kSigmaInput);
      previous_input_measurement = measured_input;
      mhe.set_newest_interval(Eigen::VectorXd::Constant(1, previous_input_measurement),
                              input_weight);
    }
    predicted_mean.push_back(kf.mean);
    predicted_covariance.push_back(kf.covariance);
    const double y = truth(0) + kSigmaPosition * normal(random);
    kf.update(C.row(0), y, kSigmaPosition * kSigmaPosition);
    mhe.set_newest_node(Eigen::VectorXd::Constant(1, y), position_weight);
    const OcpSolveResult result = mhe.feedback();
    ASSERT_TRUE(result.usable) << result.message;
    worst_state_gap =
        std::max(worst_state_gap, (mhe.newest_state() - kf.mean).cwiseAbs().maxCoeff());
    const bool was_full = mhe.window_full();
    ASSERT_EQ(mhe.shift(), ArrivalUpdateStatus::updated);
    if (was_full) {
      // Node 0 is now sample k - N + 1; its prior is the KF's prediction there.
      const int sample = k - kHorizon + 1;
      worst_covariance_gap = std::max(
          worst_covariance_gap,
          (mhe.arrival_cost().covariance() - predicted_covariance[sample]).cwiseAbs().maxCoeff());
      worst_prior_mean_gap =
          std::max(worst_prior_mean_gap,
                   (mhe.arrival_cost().state() - predicted_mean[sample]).cwiseAbs().maxCoeff());
      ++arrival_updates_checked;
    }
    ASSERT_TRUE(mhe.prepare().ready());
  }
  // Linear, unconstrained, exact arrival cost: only the QP tolerance (1e-11 on the KKT
  // residual, scaled by weights ~1e3) and the 1e-8 input regularisation separate the two.
  std::printf("%s: state gap %.2e, prior mean gap %.2e, covariance gap %.2e\n", backend,
              worst_state_gap, worst_prior_mean_gap, worst_covariance_gap);
  EXPECT_LT(worst_state_gap, 1e-8) << backend;
  // The covariance recursion is closed-form on both sides (one LDLT and one symmetric
  // eigendecomposition of 3 x 3 matrices): agreement to rounding, 1e-9 of entries <= 0.5.
  EXPECT_LT(worst_covariance_gap, 1e-9) << backend;
  EXPECT_LT(worst_prior_mean_gap, 1e-8) << backend;
  EXPECT_EQ(arrival_updates_checked, kTicks - kHorizon);
  // The bias is learnt: 60 samples of a 0.2 s period give it to a few hundredths.
  EXPECT_NEAR(mhe.newest_state()(2), truth(2), 0.15);
}

TEST(MheMatchesKalmanFilter, EndOfWindowEstimateEqualsTheFilterWithRiccati) {
  run_comparison("riccati_ipm");
}

TEST(MheMatchesKalmanFilter, EndOfWindowEstimateEqualsTheFilterWithSparseIpm) {
  run_comparison("sparse_ipm");
}

}  // namespace
}  // namespace furrow::ocp
