// RtiSolver with prepared_active_set: in a closed loop whose rate and input bounds switch on
// and off, every feedback the prepared active set answers (FeedbackPath::prepared_active_set)
// is the QP's solution (the interior point's first input to 1e-9, the QP's KKT residual), and
// every tick where a bound changes goes to the backend (qp_backend_after_check) and is solved
// there, or to active-set corrections in feedback, or, with prepare_corrections, to corrections
// at the predicted initial state in prepare.

#include <gtest/gtest.h>

#include <cstdio>

#include "furrow/ocp/qp_solver.hpp"
#include "furrow/ocp/rti_solver.hpp"
#include "interior_point_yardstick.hpp"
#include "tracking_problem.hpp"

namespace furrow::ocp {
namespace {

using testing::TrackingProblem;

using furrow::testing::interior_point_solution;

struct PathCounts {
  int prepared = 0;
  int corrected = 0;
  int after_check = 0;
  int backend = 0;
  int prepared_with_active_bounds = 0;
  int budget_stopped = 0;            ///< Backend solves the time budget stopped.
  double worst_u0_difference = 0.0;  ///< Over the prepared ticks, against the interior point.
  double worst_kkt_residual = 0.0;   ///< Over the prepared ticks, of the QP.
};

/// 40 ticks from 1.2 m beside the line with the rates bounded to 0.05 rad and 2 % per stage,
/// the plant the model itself: the bounds are active for the first seconds, then released.
PathCounts run_loop(bool prepared_active_set, int corrections, int prepare_corrections = 0,
                    double max_time_us = 0.0) {
  TrackingProblem problem;
  for (int k = 0; k < problem.ocp.horizon(); ++k) {
    problem.ocp.u_upper[k] << 0.05, 0.05, 2.0;
    problem.ocp.u_lower[k] = -problem.ocp.u_upper[k];
  }
  QpSolverOptions qp_options;
  qp_options.warm_start = true;
  qp_options.max_time_us = max_time_us;
  RtiOptions options;
  options.shift_tail = ShiftTail::zero_input;
  options.prepared_active_set = prepared_active_set;
  options.active_set_corrections = corrections;
  options.prepare_corrections = prepare_corrections;
  RtiSolver rti(problem.ocp, make_qp_solver("riccati_ipm"), qp_options, options);
  Eigen::VectorXd x_hat = TrackingProblem::displaced_state(1.2, 0.1);
  rti.rollout_from(x_hat);
  PathCounts counts;
  for (int tick = 0; tick < 40; ++tick) {
    EXPECT_TRUE(rti.prepare().ready());
    const OcpSolveResult result = rti.feedback(x_hat);
    EXPECT_TRUE(result.usable) << "tick " << tick << ": " << result.message;
    if (result.path == FeedbackPath::prepared_active_set ||
        result.path == FeedbackPath::corrected_active_set) {
      ++(result.path == FeedbackPath::prepared_active_set ? counts.prepared : counts.corrected);
      if (rti.last_active_set_prepare().active_bounds > 0) ++counts.prepared_with_active_bounds;
      const OcpQpSolution reference = interior_point_solution(rti.qp());
      counts.worst_u0_difference =
          std::max(counts.worst_u0_difference,
                   (rti.qp_solution().u[0] - reference.u[0]).cwiseAbs().maxCoeff());
      counts.worst_kkt_residual =
          std::max(counts.worst_kkt_residual, kkt_residual(rti.qp(), rti.qp_solution()));
      EXPECT_LE(result.iterations, corrections);
    } else if (result.path == FeedbackPath::qp_backend_after_check) {
      ++counts.after_check;
      EXPECT_FALSE(rti.last_active_set_check().accepted());
      EXPECT_GE(result.iterations, 1);
    } else {
      ++counts.backend;
      if (rti.last_qp_status() == QpStatus::max_time_reached) ++counts.budget_stopped;
    }
    x_hat = rti.iterate().x[1];
    rti.shift();
    problem.set_straight_reference(1.0, testing::kIntervalS * (tick + 1));
  }
  return counts;
}

TEST(RtiPreparedFeedback, EveryPreparedFeedbackIsTheQpSolution) {
  const PathCounts counts = run_loop(true, 0);
  EXPECT_EQ(counts.backend, 1) << "only the first QP has no previous solution";
  EXPECT_GE(counts.after_check, 10) << "the bounds must change";
  EXPECT_GE(counts.prepared, 10);
  EXPECT_GE(counts.prepared_with_active_bounds, 5) << "bounds must be active on the fast path";
  std::printf("prepared %d (with active bounds %d), backend after the check %d\n", counts.prepared,
              counts.prepared_with_active_bounds, counts.after_check);
  EXPECT_LT(counts.worst_u0_difference, 1e-9);
  EXPECT_LT(counts.worst_kkt_residual, 1e-9);
}

// Primal-dual active-set corrections in feedback answer most ticks where a bound changes.
TEST(RtiPreparedFeedback, CorrectedActiveSetsAreTheQpSolutionToo) {
  const PathCounts counts = run_loop(true, 4);
  EXPECT_GE(counts.corrected, 20);
  EXPECT_LE(counts.after_check, 3);
  std::printf("prepared %d, corrected %d, backend after the check %d\n", counts.prepared,
              counts.corrected, counts.after_check);
  EXPECT_LT(counts.worst_u0_difference, 1e-9);
  EXPECT_LT(counts.worst_kkt_residual, 1e-9);
}

// The loop's estimate is the prediction (the plant is the model): corrections at the predicted
// initial state in prepare leave feedback the prepared active set on every tick that 4 of them
// settle (36 of 40; 2 need more and are corrected in feedback, 1 goes on to the backend), where
// without them (the test above, the negative control) 13 are prepared and 23 corrected.
TEST(RtiPreparedFeedback, CorrectionsInPrepareAnswerAnUnchangedEstimate) {
  const PathCounts counts = run_loop(true, 4, 4);
  EXPECT_LE(counts.corrected, 2);
  EXPECT_GE(counts.prepared, 36);
  EXPECT_LE(counts.after_check, 1);
  std::printf("prepared %d, corrected %d, backend after the check %d\n", counts.prepared,
              counts.corrected, counts.after_check);
  EXPECT_LT(counts.worst_u0_difference, 1e-9);
  EXPECT_LT(counts.worst_kkt_residual, 1e-9);
}

// A QP stopped by its time budget at a usable iterate leaves its active set to the next tick,
// where the check accepts or corrects it: with a budget of 1 ns (every backend solve stops at
// its first usable iterate) only the first QP and those the corrections do not settle go to
// the backend, as without a budget (the test above). Negative control, measured with the
// active set taken from converged QPs only: 37 of the 40 ticks went to the backend, 36 of them
// stopped by the budget again.
TEST(RtiPreparedFeedback, AQpStoppedByItsTimeBudgetLeavesItsActiveSetToTheNextTick) {
  const PathCounts counts = run_loop(true, 4, 0, 1e-3);
  std::printf(
      "1 ns budget: prepared %d, corrected %d, backend %d (stopped %d), after the check "
      "%d\n",
      counts.prepared, counts.corrected, counts.backend, counts.budget_stopped, counts.after_check);
  EXPECT_GE(counts.budget_stopped, 1);
  EXPECT_GE(counts.prepared + counts.corrected, 30);
  EXPECT_LE(counts.backend + counts.after_check, 10);
  EXPECT_LT(counts.worst_u0_difference, 1e-9);
}

// Negative control: without the option the backend solves every QP.
TEST(RtiPreparedFeedback, WithoutTheOptionTheBackendSolvesEveryQp) {
  const PathCounts counts = run_loop(false, 0);
  EXPECT_EQ(counts.backend, 40);
  EXPECT_EQ(counts.prepared, 0);
  EXPECT_EQ(counts.after_check, 0);
}

TEST(RtiPreparedFeedback, AFreeInitialStateIsRefusedAtConstruction) {
  TrackingProblem problem(InitialState::free_with_arrival_cost);
  RtiOptions options;
  options.prepared_active_set = true;
  EXPECT_THROW(RtiSolver(problem.ocp, make_qp_solver("riccati_ipm"), QpSolverOptions{}, options),
               std::invalid_argument);
}

}  // namespace
}  // namespace furrow::ocp
