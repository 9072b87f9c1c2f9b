// RtiSolver::prepare() assembles, at the current iterate, the QP in deltas that the
// multiple-shooting Gauss-Newton method prescribes; feedback() only pins dx_0 and steps.

#include <gtest/gtest.h>

#include <memory>

#include "dense_reference_qp_solver.hpp"
#include "furrow/ocp/rti_solver.hpp"
#include "tracking_problem.hpp"

namespace furrow::ocp {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using testing::DenseReferenceQpSolver;
using testing::TrackingProblem;

// Gaps: every node of the iterate nudged off its rollout.
void nudge_nodes(TrackingProblem& problem, RtiSolver& rti) {
  for (int k = 0; k <= problem.ocp.horizon(); ++k) {
    rti.mutable_iterate().x[k] += 1e-2 * VectorXd::LinSpaced(10, 1.0, 2.0) * std::sin(1.0 + k);
  }
}

// An iterate with gaps: a rollout with varied inputs, then every node nudged.
void perturbed_iterate(TrackingProblem& problem, RtiSolver& rti) {
  ShootingTrajectory& w = rti.mutable_iterate();
  for (int k = 0; k < problem.ocp.horizon(); ++k) w.u[k] << 0.02 * k, -0.01 * k, 0.5 * (k % 3);
  rti.rollout_from(TrackingProblem::displaced_state(0.3, 0.05));
  nudge_nodes(problem, rti);
}

TEST(RtiQpAssembly, LinearisesEveryIntervalAtTheIterateWithGapsAsOffsets) {
  TrackingProblem problem;
  RtiSolver rti(problem.ocp, std::make_unique<DenseReferenceQpSolver>(), QpSolverOptions{});
  perturbed_iterate(problem, rti);
  ASSERT_TRUE(rti.prepare().ready());
  const OcpQp& qp = rti.qp();
  const ShootingTrajectory& w = rti.iterate();
  for (int k = 0; k < problem.ocp.horizon(); ++k) {
    VectorXd x_next(10);
    MatrixXd A(10, 10), B(10, 3), P(10, 4);
    problem.dynamics.linearize(w.x[k], w.u[k], problem.ocp.parameters, x_next, A, B, P);
    EXPECT_EQ(qp.A[k], A) << k;
    EXPECT_EQ(qp.B[k], B) << k;
    EXPECT_LT((qp.b[k] - (x_next - w.x[k + 1])).lpNorm<Eigen::Infinity>(), 1e-15) << k;
    EXPECT_GT(qp.b[k].norm(), 1e-3) << "the nudged iterate must have gaps";
  }
}

TEST(RtiQpAssembly, UsesTheGaussNewtonHessianAndTheObjectiveGradient) {
  TrackingProblem problem;
  RtiSolver rti(problem.ocp, std::make_unique<DenseReferenceQpSolver>(), QpSolverOptions{});
  perturbed_iterate(problem, rti);
  ASSERT_TRUE(rti.prepare().ready());
  const OcpQp& qp = rti.qp();
  VectorXd stage_diagonal(10);
  stage_diagonal << 4, 4, 0, 8, 8, 0, 0, 0, 0, 0;  // 2 Q on x, nothing on u_prev
  VectorXd terminal_diagonal(10);
  terminal_diagonal << 40, 40, 0, 80, 80, 0, 0, 0, 0, 0;  // 2 S
  for (int k = 0; k < problem.ocp.horizon(); ++k) {
    EXPECT_EQ(qp.Q[k], MatrixXd(stage_diagonal.asDiagonal())) << k;
    EXPECT_EQ(qp.S[k], MatrixXd::Zero(3, 10)) << k;
    EXPECT_EQ(qp.R[k], MatrixXd(14.0 * MatrixXd::Identity(3, 3))) << k;
  }
  EXPECT_EQ(qp.Q[problem.ocp.horizon()], MatrixXd(terminal_diagonal.asDiagonal()));

  // q_k, r_k are the gradient of the NLP objective. The objective is quadratic, so a central
  // difference is exact up to rounding (~1e-16 * |J| / h ~ 1e-9 for J ~ 1e2, h = 1e-5).
  ShootingTrajectory probe = rti.iterate();
  const double h = 1e-5;
  for (int k = 0; k <= problem.ocp.horizon(); ++k) {
    for (int i = 0; i < 10; ++i) {
      const double saved = probe.x[k](i);
      probe.x[k](i) = saved + h;
      const double plus = problem.ocp.objective(probe);
      probe.x[k](i) = saved - h;
      const double minus = problem.ocp.objective(probe);
      probe.x[k](i) = saved;
      EXPECT_NEAR(qp.q[k](i), (plus - minus) / (2 * h), 1e-6) << "q_" << k << "(" << i << ")";
    }
    if (k == problem.ocp.horizon()) break;
    for (int i = 0; i < 3; ++i) {
      const double saved = probe.u[k](i);
      probe.u[k](i) = saved + h;
      const double plus = problem.ocp.objective(probe);
      probe.u[k](i) = saved - h;
      const double minus = problem.ocp.objective(probe);
      probe.u[k](i) = saved;
      EXPECT_NEAR(qp.r[k](i), (plus - minus) / (2 * h), 1e-6) << "r_" << k << "(" << i << ")";
    }
  }
}

TEST(RtiQpAssembly, ShiftsBoundsByTheIterateAndFreesThePinnedInitialNode) {
  TrackingProblem problem;
  RtiSolver rti(problem.ocp, std::make_unique<DenseReferenceQpSolver>(), QpSolverOptions{});
  perturbed_iterate(problem, rti);
  ASSERT_TRUE(rti.prepare().ready());
  const OcpQp& qp = rti.qp();
  const ShootingTrajectory& w = rti.iterate();
  EXPECT_TRUE(qp.initial_state_fixed);
  EXPECT_TRUE((qp.x_lower[0].array() == -kInfinity).all());
  EXPECT_TRUE((qp.x_upper[0].array() == kInfinity).all());
  for (int k = 1; k <= problem.ocp.horizon(); ++k) {
    EXPECT_DOUBLE_EQ(qp.x_lower[k](7), -35 * testing::kDegree - w.x[k](7)) << k;
    EXPECT_DOUBLE_EQ(qp.x_upper[k](9), 100.0 - w.x[k](9)) << k;
    EXPECT_EQ(qp.x_lower[k](0), -kInfinity) << k;
  }
  for (int k = 0; k < problem.ocp.horizon(); ++k) {
    EXPECT_TRUE((qp.u_lower[k].array() == -kInfinity).all()) << k;
  }
}

TEST(RtiQpAssembly, FeedbackPinsTheInitialDeltaAndLandsTheIterateOnTheEstimate) {
  TrackingProblem problem;
  RtiSolver rti(problem.ocp, std::make_unique<DenseReferenceQpSolver>(), QpSolverOptions{});
  rti.rollout_from(TrackingProblem::displaced_state(0.0, 0.0));
  for (auto& u : rti.mutable_iterate().u) u.setZero();
  rti.rollout_from(TrackingProblem::displaced_state(0.0, 0.0));
  ASSERT_TRUE(rti.prepare().ready());
  const VectorXd x_old = rti.iterate().x[0];
  const VectorXd x_hat = TrackingProblem::displaced_state(0.2, 0.03);
  const OcpSolveResult result = rti.feedback(x_hat);
  ASSERT_TRUE(result.usable) << result.message;
  EXPECT_EQ(result.termination, OcpTermination::converged);
  EXPECT_LT((rti.qp().initial_state - (x_hat - x_old)).lpNorm<Eigen::Infinity>(), 1e-15);
  EXPECT_LT((rti.iterate().x[0] - x_hat).lpNorm<Eigen::Infinity>(), 1e-12);
  // The cost is built from the linearisation point's and the QP's objective, not re-evaluated.
  EXPECT_NEAR(result.cost, problem.ocp.objective(rti.iterate()), 1e-12);
  EXPECT_GT(result.cost, 1.0);  // Not a trivial zero: 1.67 measured.
  EXPECT_FALSE(rti.prepared()) << "a used QP must be prepared again";
  EXPECT_EQ(rti.feedback(x_hat).termination, OcpTermination::invalid_input);
}

TEST(RtiQpAssembly, AddsTheArrivalCostWhenTheInitialStateIsFree) {
  TrackingProblem problem(InitialState::free_with_arrival_cost);
  problem.ocp.arrival_weight = VectorXd::LinSpaced(10, 1.0, 10.0).asDiagonal();
  problem.ocp.arrival_state = TrackingProblem::displaced_state(0.1, 0.0);
  RtiSolver rti(problem.ocp, std::make_unique<DenseReferenceQpSolver>(), QpSolverOptions{});
  // A gap-free rollout from off x_bar keeps every bound inactive for the dense reference.
  rti.rollout_from(TrackingProblem::displaced_state(0.3, 0.02));
  ASSERT_TRUE(rti.prepare().ready());
  const OcpQp& qp = rti.qp();
  EXPECT_FALSE(qp.initial_state_fixed);
  VectorXd stage_diagonal(10);
  stage_diagonal << 4, 4, 0, 8, 8, 0, 0, 0, 0, 0;
  const MatrixXd expected_q0 =
      MatrixXd(stage_diagonal.asDiagonal()) + 2.0 * problem.ocp.arrival_weight;
  EXPECT_LT((qp.Q[0] - expected_q0).lpNorm<Eigen::Infinity>(), 1e-15);
  VectorXd residual(10);
  problem.ocp.stage_cost().residual(rti.iterate().x[0], rti.iterate().u[0],
                                    problem.ocp.stage_reference[0], residual);
  const VectorXd expected_gradient =
      stage_diagonal.asDiagonal() * residual +
      2.0 * problem.ocp.arrival_weight * (rti.iterate().x[0] - problem.ocp.arrival_state);
  EXPECT_LT((qp.q[0] - expected_gradient).lpNorm<Eigen::Infinity>(), 1e-12);
  EXPECT_EQ(rti.feedback(VectorXd::Zero(10)).termination, OcpTermination::invalid_input);
  const OcpSolveResult free_result = rti.feedback();
  EXPECT_TRUE(free_result.usable) << free_result.message;
}

TEST(RtiQpAssembly, RefusesNonFiniteAndInconsistentData) {
  TrackingProblem problem;
  RtiSolver rti(problem.ocp, std::make_unique<DenseReferenceQpSolver>(), QpSolverOptions{});
  rti.rollout_from(TrackingProblem::displaced_state(0.0, 0.0));
  problem.ocp.parameters(0) = std::nan("");
  EXPECT_EQ(rti.prepare().termination, OcpTermination::non_finite);
  problem.ocp.parameters(0) = 1.0;
  problem.ocp.x_lower[3](9) = 200.0;
  EXPECT_EQ(rti.prepare().termination, OcpTermination::infeasible);
  problem.ocp.x_lower[3](9) = 0.0;
  ASSERT_TRUE(rti.prepare().ready());
  VectorXd x_hat = TrackingProblem::displaced_state(0.0, 0.0);
  x_hat(2) = std::numeric_limits<double>::infinity();
  const ShootingTrajectory before = rti.iterate();
  EXPECT_EQ(rti.feedback(x_hat).termination, OcpTermination::non_finite);
  EXPECT_EQ(rti.iterate().x[1], before.x[1]) << "a refused feedback leaves the iterate alone";
}

// The feedback's cost is the linearisation point's plus the QP objective of the step, less the
// input regularisation: it must be the objective re-evaluated at the new iterate, also with an
// arrival cost, a regularised input block and bounds active (the tractor pinned at its stop).
TEST(RtiFeedbackCost, IsTheObjectiveAtTheNewIterate) {
  for (const InitialState initial : {InitialState::fixed, InitialState::free_with_arrival_cost}) {
    for (const double regularization : {0.0, 0.5}) {
      SCOPED_TRACE(::testing::Message() << "free x_0: " << (initial != InitialState::fixed)
                                        << ", input regularisation " << regularization);
      TrackingProblem problem(initial);
      problem.ocp.arrival_weight = VectorXd::LinSpaced(10, 1.0, 10.0).asDiagonal();
      problem.ocp.arrival_state = TrackingProblem::displaced_state(0.4, 0.1);
      RtiOptions options;
      options.input_regularization = regularization;
      RtiSolver rti(problem.ocp, make_qp_solver("riccati_ipm"), QpSolverOptions{}, options);
      // On the line, with gaps.
      for (auto& u : rti.mutable_iterate().u) u.setZero();
      rti.rollout_from(TrackingProblem::displaced_state(0.0, 0.0));
      nudge_nodes(problem, rti);
      ASSERT_TRUE(rti.prepare().ready());
      const VectorXd x_hat = TrackingProblem::displaced_state(1.5, 0.4);
      const OcpSolveResult result =
          initial == InitialState::fixed ? rti.feedback(x_hat) : rti.feedback();
      ASSERT_TRUE(result.usable) << result.message;
      const double objective = problem.ocp.objective(rti.iterate());
      EXPECT_NEAR(result.cost, objective, 1e-12 * objective);
      EXPECT_GT(objective, 0.5);  // Not a trivial zero: 142.7 (fixed x_0), 0.91 (free x_0).
      int at_stop = 0;
      for (int k = 1; k <= problem.ocp.horizon(); ++k) {
        at_stop += std::abs(std::abs(rti.iterate().x[k](7)) - 35 * testing::kDegree) < 1e-6;
      }
      if (initial == InitialState::fixed) EXPECT_GT(at_stop, 0) << "no bound is active";
    }
  }
}

TEST(RtiShift, MovesNodesOneIntervalAheadAndHoldsTheInputAtTheTail) {
  TrackingProblem problem;
  RtiSolver rti(problem.ocp, std::make_unique<DenseReferenceQpSolver>(), QpSolverOptions{},
                RtiOptions{ShiftTail::zero_input});
  ShootingTrajectory& w = rti.mutable_iterate();
  for (int k = 0; k < problem.ocp.horizon(); ++k) w.u[k] << 0.01 * (k + 1), 0.0, 0.1;
  rti.rollout_from(TrackingProblem::displaced_state(0.0, 0.0));
  const ShootingTrajectory before = rti.iterate();
  rti.shift();
  const int n = problem.ocp.horizon();
  for (int k = 0; k < n; ++k) EXPECT_EQ(rti.iterate().x[k], before.x[k + 1]) << k;
  for (int k = 0; k + 1 < n; ++k) EXPECT_EQ(rti.iterate().u[k], before.u[k + 1]) << k;
  EXPECT_EQ(rti.iterate().u[n - 1], VectorXd::Zero(3));
  VectorXd tail(10);
  problem.dynamics.simulate(before.x[n], VectorXd::Zero(3), problem.ocp.parameters, tail);
  EXPECT_EQ(rti.iterate().x[n], tail);
}

}  // namespace
}  // namespace furrow::ocp
