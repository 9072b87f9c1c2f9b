// RTI iterated on a fixed estimate (many prepare/feedback rounds, no shift) is a full
// Gauss-Newton method, so it must reach the NLP solution that Ipopt finds on the same
// multiple-shooting problem.

#include <gtest/gtest.h>

#include <memory>

#include "dense_reference_qp_solver.hpp"
#include "furrow/ocp/ipopt_ocp_solver.hpp"
#include "furrow/ocp/rti_solver.hpp"
#include "tracking_problem.hpp"

namespace furrow::ocp {
namespace {

using Eigen::VectorXd;
using testing::DenseReferenceQpSolver;
using testing::TrackingProblem;

struct Gap {
  double state = 0.0;
  double input = 0.0;
};

Gap max_difference(const ShootingTrajectory& a, const ShootingTrajectory& b) {
  Gap gap;
  for (std::size_t k = 0; k < a.x.size(); ++k) {
    gap.state = std::max(gap.state, (a.x[k] - b.x[k]).lpNorm<Eigen::Infinity>());
  }
  for (std::size_t k = 0; k < a.u.size(); ++k) {
    gap.input = std::max(gap.input, (a.u[k] - b.u[k]).lpNorm<Eigen::Infinity>());
  }
  return gap;
}

// Ipopt stops at tol = 1e-10 on its scaled NLP error and the Gauss-Newton contraction makes
// the last RTI steps < 1e-10, so what is left is Ipopt's own accuracy. Its L-BFGS iterate is
// least accurate in the flattest direction, the HP rate (%, weight 7 over a 0..100 range);
// 1e-6 in states (m, rad, m/s) and 1e-5 in inputs (rad, %) allow for that and still fail on
// any difference in model, cost, bounds or sensitivities (those move the solution by >1e-3).
constexpr double kStateTolerance = 1e-6;
constexpr double kInputTolerance = 1e-5;

void run_to_convergence(RtiSolver& rti, const VectorXd* x_hat, int rounds, double& last_step) {
  for (int round = 0; round < rounds; ++round) {
    ASSERT_TRUE(rti.prepare().ready());
    const OcpSolveResult result = x_hat != nullptr ? rti.feedback(*x_hat) : rti.feedback();
    ASSERT_TRUE(result.usable) << "round " << round << ": " << result.message;
    last_step = 0.0;
    for (const auto& dx : rti.qp_solution().x) last_step = std::max(last_step, dx.norm());
    for (const auto& du : rti.qp_solution().u) last_step = std::max(last_step, du.norm());
  }
}

TEST(RtiVersusIpopt, FixedInitialStateReachesIpoptsSolution) {
  TrackingProblem problem;
  RtiSolver rti(problem.ocp, std::make_unique<DenseReferenceQpSolver>(), QpSolverOptions{});
  const VectorXd x_hat = TrackingProblem::displaced_state(0.4, 0.08);
  rti.rollout_from(x_hat);
  ShootingTrajectory guess = rti.iterate();

  double last_step = 0.0;
  run_to_convergence(rti, &x_hat, 30, last_step);
  EXPECT_LT(last_step, 1e-10) << "Gauss-Newton must have converged";
  EXPECT_LT(problem.ocp.max_gap(rti.iterate()), 1e-10);

  IpoptOcpSolver ipopt(problem.ocp);
  const OcpSolveResult reference = ipopt.solve(x_hat, guess);
  ASSERT_EQ(reference.termination, OcpTermination::converged) << reference.message;
  ASSERT_TRUE(reference.usable);
  EXPECT_GT(reference.iterations, 0);
  EXPECT_LT(reference.kkt_residual, 1e-6);

  const Gap gap = max_difference(rti.iterate(), guess);
  EXPECT_LT(gap.state, kStateTolerance);
  EXPECT_LT(gap.input, kInputTolerance);
  EXPECT_NEAR(problem.ocp.objective(rti.iterate()), reference.cost, 1e-8 * reference.cost);
  // The problem is not trivial: the solution steers back to the line.
  EXPECT_GT(std::abs(rti.iterate().x[1](7)), 1e-2);
}

TEST(RtiVersusIpopt, FreeInitialStateWithArrivalCostReachesIpoptsSolution) {
  TrackingProblem problem(InitialState::free_with_arrival_cost);
  VectorXd arrival_diagonal(10);
  arrival_diagonal << 10, 10, 0.1, 10, 10, 0.1, 1, 1, 1, 1;
  problem.ocp.arrival_weight = arrival_diagonal.asDiagonal();
  problem.ocp.arrival_state = TrackingProblem::displaced_state(0.4, 0.08);
  RtiSolver rti(problem.ocp, std::make_unique<DenseReferenceQpSolver>(), QpSolverOptions{});
  rti.rollout_from(problem.ocp.arrival_state);
  ShootingTrajectory guess = rti.iterate();

  double last_step = 0.0;
  run_to_convergence(rti, nullptr, 30, last_step);
  EXPECT_LT(last_step, 1e-10);

  IpoptOcpSolver ipopt(problem.ocp);
  const OcpSolveResult reference = ipopt.solve(guess);
  ASSERT_EQ(reference.termination, OcpTermination::converged) << reference.message;
  const Gap gap = max_difference(rti.iterate(), guess);
  EXPECT_LT(gap.state, kStateTolerance);
  EXPECT_LT(gap.input, kInputTolerance);
  // The arrival cost trades against tracking: x_0 moves off x_bar towards the line.
  EXPECT_GT((rti.iterate().x[0] - problem.ocp.arrival_state).norm(), 1e-3);
}

TEST(IpoptOcpSolver, ReportsAnInconsistentBoundAsInfeasible) {
  TrackingProblem problem;
  problem.ocp.x_lower[4](9) = 150.0;
  IpoptOcpSolver ipopt(problem.ocp);
  ShootingTrajectory guess(problem.ocp.horizon(), 10, 3);
  const OcpSolveResult result = ipopt.solve(TrackingProblem::displaced_state(0, 0), guess);
  EXPECT_EQ(result.termination, OcpTermination::infeasible);
  EXPECT_FALSE(result.usable);
}

}  // namespace
}  // namespace furrow::ocp
