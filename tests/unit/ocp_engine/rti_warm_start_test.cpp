// The RTI's warm-started QP (qp_options.warm_start): shift() moves the last QP's multipliers one
// stage ahead with the nodes, the next QP starts from them and a zero step, and reaches the same
// solution as a cold start in fewer interior point iterations; a guess the solver did not make
// itself starts from centred multipliers.

#include <gtest/gtest.h>

#include <memory>
#include <numeric>
#include <vector>

#include "furrow/ocp/rti_solver.hpp"
#include "tracking_problem.hpp"

namespace furrow::ocp {
namespace {

using Eigen::VectorXd;
using testing::TrackingProblem;

QpSolverOptions options(bool warm) {
  QpSolverOptions o;
  o.warm_start = warm;
  return o;
}

double max_difference(const std::vector<VectorXd>& a, const std::vector<VectorXd>& b) {
  double difference = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    difference = std::max(difference, (a[k] - b[k]).lpNorm<Eigen::Infinity>());
  }
  return difference;
}

// Both solves end with a KKT residual <= 1e-8 (the default tolerance). The QP is strictly
// convex in the inputs (R = 2 * 7 on du) and the states follow from them through the dynamics,
// so two such solutions differ by the residual over the smallest curvature times the horizon's
// gain: 1e-6 leaves a factor of 100 above the differences measured (<= 1e-8) and is 4 orders
// below the steps themselves (0.1 to 10 in m, rad and %).
constexpr double kSameSolution = 1e-6;

// 1.5 m beside the line and 0.3 rad off: the tractor steering sits on its 35 deg bound for
// the first ticks and leaves it, so the active set changes along the run.
VectorXd start_state() {
  return TrackingProblem::displaced_state(1.5, 0.3);
}

struct RunCounts {
  std::vector<int> warm, cold;  ///< Iterations per tick (tick 0 excluded: no previous QP).
  int ticks_on_bound = 0;
};

/// Closed loop of the RTI with a warm-started riccati_ipm from `x0`, the estimate landing on the
/// prediction up to `push_m` sideways per tick; every tick's QP is solved cold as well, by a
/// second riccati_ipm, and the two solutions must agree.
RunCounts run_against_cold(const VectorXd& x0, double push_m, int ticks) {
  TrackingProblem problem;
  RtiSolver rti(problem.ocp, make_qp_solver("riccati_ipm"), options(true),
                RtiOptions{ShiftTail::zero_input});
  std::unique_ptr<OcpQpSolver> cold = make_qp_solver("riccati_ipm");
  cold->setup(rti.qp().dims, options(false));
  OcpQpSolution cold_solution(rti.qp().dims);

  RunCounts counts;
  VectorXd x_hat = x0;
  rti.rollout_from(x_hat);
  for (int tick = 0; tick < ticks; ++tick) {
    problem.set_straight_reference(1.0, tick * testing::kIntervalS);
    EXPECT_TRUE(rti.prepare().ready());
    const OcpSolveResult warm = rti.feedback(x_hat);
    EXPECT_EQ(warm.termination, OcpTermination::converged) << "tick " << tick << warm.message;
    const QpSolveReport reference = cold->solve(rti.qp(), cold_solution);
    EXPECT_EQ(reference.status, QpStatus::converged) << "tick " << tick;
    EXPECT_LT(max_difference(rti.qp_solution().x, cold_solution.x), kSameSolution) << tick;
    EXPECT_LT(max_difference(rti.qp_solution().u, cold_solution.u), kSameSolution) << tick;
    EXPECT_LE(warm.kkt_residual, 1e-8);
    if (tick > 0) {
      counts.warm.push_back(warm.iterations);
      counts.cold.push_back(reference.iterations);
    }
    counts.ticks_on_bound += std::abs(rti.iterate().x[1](7)) > 35 * testing::kDegree - 1e-6;
    x_hat = rti.iterate().x[1];  // The model is the plant: the estimate lands on the prediction.
    x_hat(1) += push_m;          // ... up to a push, so no QP is the previous one shifted.
    rti.shift();
  }
  return counts;
}

int sum(const std::vector<int>& v) {
  return std::accumulate(v.begin(), v.end(), 0);
}

TEST(RtiWarmStart, ShiftedQpOfASettledLoopConvergesInOneIteration) {
  // 30 cm off the line, bounds inactive, a 1 cm push every tick: the QP changes by the new
  // tail interval and the push only. Measured: 1 iteration every tick warm, 6 to 8 cold.
  const RunCounts counts = run_against_cold(TrackingProblem::displaced_state(0.3, 0.05), 0.01, 25);
  ASSERT_EQ(counts.warm.size(), 24u);
  for (std::size_t i = 0; i < counts.warm.size(); ++i) {
    EXPECT_LE(counts.warm[i], 2) << "tick " << i + 1;
    EXPECT_LT(counts.warm[i], counts.cold[i]) << "tick " << i + 1;
  }
  EXPECT_LT(3 * sum(counts.warm), sum(counts.cold));
}

TEST(RtiWarmStart, AChangingActiveSetFallsBackToTheColdStartAtTheCostOfOneIteration) {
  // On and off the steering bound with a 1 cm push every tick: the shifted multipliers ignore
  // the bounds that become active, the first warm step is blocked, and the solver restarts
  // cold. Measured: the cold count + 1 while the steering works the bound, 1 once settled.
  const RunCounts counts = run_against_cold(start_state(), 0.01, 25);
  EXPECT_GT(counts.ticks_on_bound, 0) << "the run must reach the steering bound";
  EXPECT_LT(counts.ticks_on_bound, 24) << "and leave it";
  for (std::size_t i = 0; i < counts.warm.size(); ++i) {
    EXPECT_LE(counts.warm[i], counts.cold[i] + 1) << "tick " << i + 1;
  }
}

TEST(RtiWarmStart, ShiftMovesTheMultipliersOneStageAhead) {
  TrackingProblem problem;
  RtiSolver rti(problem.ocp, make_qp_solver("riccati_ipm"), options(true),
                RtiOptions{ShiftTail::zero_input});
  rti.rollout_from(start_state());
  ASSERT_TRUE(rti.prepare().ready());
  ASSERT_TRUE(rti.feedback(start_state()).usable);
  const OcpQpSolution before = rti.qp_solution();
  rti.shift();
  const OcpQpSolution& after = rti.qp_solution();
  const int n = problem.ocp.horizon();
  for (int k = 0; k + 1 < n; ++k) {
    EXPECT_EQ(after.pi[k], before.pi[k + 1]) << k;
    EXPECT_EQ(after.lam_x_lower[k], before.lam_x_lower[k + 1]) << k;
    EXPECT_EQ(after.lam_x_upper[k], before.lam_x_upper[k + 1]) << k;
    EXPECT_EQ(after.lam_u_lower[k], before.lam_u_lower[k + 1]) << k;
    EXPECT_EQ(after.lam_u_upper[k], before.lam_u_upper[k + 1]) << k;
  }
  EXPECT_EQ(after.pi[n - 1], before.pi[n - 1]);
  EXPECT_EQ(after.lam_x_upper[n], before.lam_x_upper[n]);
  EXPECT_EQ(after.lam_x_upper[n - 1], before.lam_x_upper[n]);
  // The steering bound was active, so the shifted multipliers carry information.
  double largest = 0.0;
  for (const auto& lam : after.lam_x_upper) largest = std::max(largest, lam.maxCoeff());
  for (const auto& lam : after.lam_x_lower) largest = std::max(largest, lam.maxCoeff());
  EXPECT_GT(largest, 1e-3);
}

TEST(RtiWarmStart, ARebuiltGuessStartsFromCentredMultipliersLikeAFreshSolver) {
  // A solver that has run (and holds multipliers) and a fresh one, both handed the same
  // guess: after rollout_from() or discard_qp_warm_start() the first QP must not start from the
  // stale multipliers, so both take exactly the same iterations to the same step.
  TrackingProblem used_problem, fresh_problem;
  RtiSolver used(used_problem.ocp, make_qp_solver("riccati_ipm"), options(true),
                 RtiOptions{ShiftTail::zero_input});
  used.rollout_from(start_state());
  const VectorXd elsewhere = TrackingProblem::displaced_state(-0.5, -0.1);

  for (const bool through_discard : {false, true}) {
    for (int tick = 0; tick < 3; ++tick) {  // Multipliers of the old guess.
      ASSERT_TRUE(used.prepare().ready());
      ASSERT_TRUE(used.feedback(start_state()).usable);
    }
    RtiSolver fresh(fresh_problem.ocp, make_qp_solver("riccati_ipm"), options(true),
                    RtiOptions{ShiftTail::zero_input});
    fresh.rollout_from(elsewhere);
    if (through_discard) {
      used.mutable_iterate() = fresh.iterate();
      used.discard_qp_warm_start();
    } else {
      used.mutable_iterate().u = fresh.iterate().u;
      used.rollout_from(elsewhere);
    }
    ASSERT_TRUE(used.prepare().ready());
    ASSERT_TRUE(fresh.prepare().ready());
    const OcpSolveResult a = used.feedback(elsewhere);
    const OcpSolveResult b = fresh.feedback(elsewhere);
    ASSERT_TRUE(a.usable && b.usable);
    EXPECT_GT(b.iterations, 1);
    EXPECT_EQ(a.iterations, b.iterations) << "through discard: " << through_discard;
    EXPECT_EQ(max_difference(used.qp_solution().u, fresh.qp_solution().u), 0.0);
  }
}

}  // namespace
}  // namespace furrow::ocp
