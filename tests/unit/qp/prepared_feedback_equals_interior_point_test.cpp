// ActiveSetRiccati: factorised for the active set of a guess before the initial state is
// known, its rolled-out solution is the QP's (the interior point's, to 1e-9, with the QP's KKT
// residual) whenever its check accepts it, and the check refuses it when a bound enters or
// leaves the active set. prepare() and feedback() allocate nothing.

#include <gtest/gtest.h>

#include "allocation_counter.hpp"
#include "furrow/ocp/active_set_riccati.hpp"
#include "furrow/ocp/qp_solver.hpp"
#include "interior_point_yardstick.hpp"
#include "qp_test_problems.hpp"

namespace furrow::ocp {
namespace {

constexpr double kCheckTolerance = 1e-8;

using furrow::testing::interior_point_solution;

int active_bounds_of(const OcpQpSolution& s) {
  int count = 0;
  for (const auto* side : {&s.lam_x_lower, &s.lam_x_upper, &s.lam_u_lower, &s.lam_u_upper}) {
    for (const auto& lam : *side) count += static_cast<int>((lam.array() > 1e-6).count());
  }
  return count;
}

struct Prepared {
  ActiveSetPrepareResult prepared;
  ActiveSetFeedbackResult checked;
  OcpQpSolution solution;
};

/// Prepares `qp` for the active set of `guess` and rolls it out from qp.initial_state.
Prepared prepare_and_roll_out(const OcpQp& qp, const OcpQpSolution& guess) {
  ActiveSetRiccati riccati;
  riccati.setup(qp.dims, kCheckTolerance);
  Prepared out{riccati.prepare(qp, guess), {}, OcpQpSolution(qp.dims)};
  out.checked = riccati.feedback(qp, out.solution);
  return out;
}

/// Moves the initial state of `qp` by `scale` times a fixed direction (lateral offset and yaw).
OcpQp with_initial_state_moved(OcpQp qp, double scale) {
  qp.initial_state(1) += 0.05 * scale;
  qp.initial_state(2) -= 0.02 * scale;
  qp.initial_state(4) += 0.05 * scale;
  return qp;
}

// The guess is the solution of a neighbouring QP (the initial state 5 cm and 0.02 rad away), as
// the shifted previous solution is in the RTI: the bounds it holds active stay active.
TEST(PreparedFeedback, EqualsTheInteriorPointSolutionWithInputBoundsActive) {
  const OcpQp neighbour = testing::nmpc_shaped_qp();
  const OcpQpSolution guess = interior_point_solution(neighbour);
  ASSERT_GE(active_bounds_of(guess), 3) << "the steering must be driven into its bounds";
  const OcpQp qp = with_initial_state_moved(neighbour, 1.0);
  const OcpQpSolution reference = interior_point_solution(qp);

  const Prepared out = prepare_and_roll_out(qp, guess);
  ASSERT_TRUE(out.prepared.ready()) << out.prepared.message;
  EXPECT_EQ(out.prepared.active_bounds, active_bounds_of(reference));
  ASSERT_TRUE(out.checked.accepted()) << out.checked.message;
  EXPECT_LT((out.solution.u[0] - reference.u[0]).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT(testing::max_primal_difference(out.solution, reference), 1e-8);
  EXPECT_LT(kkt_residual(qp, out.solution), 1e-9);
  EXPECT_NEAR(out.checked.objective, qp_objective(qp, out.solution), 1e-9);
  EXPECT_NEAR(out.checked.objective, qp_objective(qp, reference), 1e-8);
}

// The input-rate QP's bounds are on the previous-input states x_{k+1}: each is eliminated
// through the input that drives it (B's row of a previous input is a unit row).
TEST(PreparedFeedback, EqualsTheInteriorPointSolutionWithStateBoundsActive) {
  const OcpQp neighbour = testing::input_rate_qp(7);
  const OcpQpSolution guess = interior_point_solution(neighbour);
  ASSERT_GE(active_bounds_of(guess), 2) << "some previous-input bound must be active";
  OcpQp qp = neighbour;
  qp.initial_state *= 1.0 + 1e-3;
  const OcpQpSolution reference = interior_point_solution(qp);

  const Prepared out = prepare_and_roll_out(qp, guess);
  ASSERT_TRUE(out.prepared.ready()) << out.prepared.message;
  ASSERT_TRUE(out.checked.accepted()) << out.checked.message;
  EXPECT_LT((out.solution.u[0] - reference.u[0]).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT(testing::max_primal_difference(out.solution, reference), 1e-8);
  EXPECT_LT(kkt_residual(qp, out.solution), 1e-9);
}

// A guess without active bounds, for a QP that drives the steering into its bounds: the
// unconstrained solution crosses them and the check says so.
TEST(PreparedFeedback, FallsBackWhenABoundBecomesActive) {
  const OcpQp qp = testing::nmpc_shaped_qp();
  const OcpQpSolution no_active_bound(qp.dims);  // Every multiplier zero.
  const Prepared out = prepare_and_roll_out(qp, no_active_bound);
  ASSERT_TRUE(out.prepared.ready()) << out.prepared.message;
  EXPECT_EQ(out.prepared.active_bounds, 0);
  EXPECT_EQ(out.checked.check, ActiveSetCheck::bound_violated);
  EXPECT_EQ(out.checked.message, "a bound outside the prepared active set is violated");
  EXPECT_GT(out.checked.bound_violation, 0.01);
}

// From that same wrong guess, primal-dual active-set corrections reach the QP's solution.
TEST(PreparedFeedback, CorrectionsReachTheInteriorPointSolution) {
  const OcpQp qp = testing::nmpc_shaped_qp();
  const OcpQpSolution reference = interior_point_solution(qp);
  ActiveSetRiccati riccati;
  riccati.setup(qp.dims, kCheckTolerance);
  OcpQpSolution solution(qp.dims);
  ASSERT_TRUE(riccati.prepare(qp, OcpQpSolution(qp.dims)).ready());
  ActiveSetFeedbackResult checked = riccati.feedback(qp, solution);
  int corrections = 0;
  while (!checked.accepted() && corrections < 10) {
    checked = riccati.correct(qp, solution);
    ++corrections;
  }
  ASSERT_TRUE(checked.accepted()) << checked.message;
  EXPECT_GE(corrections, 1);
  EXPECT_LT((solution.u[0] - reference.u[0]).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT(kkt_residual(qp, solution), 1e-9);
}

TEST(PreparedFeedback, ACorrectionNeedsARollOutOfTheSameQp) {
  const OcpQp qp = testing::nmpc_shaped_qp();
  ActiveSetRiccati riccati;
  riccati.setup(qp.dims, kCheckTolerance);
  OcpQpSolution solution(qp.dims);
  ASSERT_TRUE(riccati.prepare(qp, solution).ready());
  const ActiveSetFeedbackResult refused = riccati.correct(qp, solution);
  EXPECT_EQ(refused.check, ActiveSetCheck::not_prepared);
  EXPECT_EQ(refused.message, "a correction without a roll-out of this QP");
}

// A guess holding every input bound active where the solution leaves most of them: some
// multiplier comes out negative.
TEST(PreparedFeedback, FallsBackWhenAnActiveBoundIsReleased) {
  const OcpQp qp = testing::nmpc_shaped_qp();
  const OcpQpSolution reference = interior_point_solution(qp);
  OcpQpSolution all_upper_active = reference;
  for (auto& lam : all_upper_active.lam_u_upper) lam.setConstant(1e3);
  for (auto& lam : all_upper_active.lam_u_lower) lam.setZero();
  const Prepared out = prepare_and_roll_out(qp, all_upper_active);
  ASSERT_TRUE(out.prepared.ready()) << out.prepared.message;
  EXPECT_EQ(out.prepared.active_bounds, 3 * qp.dims.horizon);
  EXPECT_FALSE(out.checked.accepted());
  EXPECT_GT(out.checked.multiplier_violation, 0.01);
}

// Negative control for the comparisons above: the solution of a wrong active set is far from
// the interior point's, so the 1e-9 agreement is no tautology of the comparison.
TEST(PreparedFeedbackNegativeControl, AWrongActiveSetGivesAnotherSolution) {
  const OcpQp qp = testing::nmpc_shaped_qp();
  const OcpQpSolution reference = interior_point_solution(qp);
  const Prepared out = prepare_and_roll_out(qp, OcpQpSolution(qp.dims));
  EXPECT_GT((out.solution.u[0] - reference.u[0]).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_GT(kkt_residual(qp, out.solution), 1e-3);
}

// A bound on a state that several inputs drive cannot be eliminated through one input.
TEST(PreparedFeedback, RefusesAnActiveBoundNoSingleInputDrives) {
  const OcpQpDimensions d{8, 4, 2};
  const OcpQp qp = testing::random_qp(d, 3);
  OcpQpSolution guess(d);
  for (auto& lam : guess.lam_x_upper) lam.setConstant(1e3);
  ActiveSetRiccati riccati;
  riccati.setup(d, kCheckTolerance);
  const ActiveSetPrepareResult prepared = riccati.prepare(qp, guess);
  EXPECT_EQ(prepared.status, ActiveSetStatus::not_representable);
  EXPECT_EQ(prepared.message, "an active state bound is driven by no single input");
  OcpQpSolution solution(d);
  EXPECT_EQ(riccati.feedback(qp, solution).check, ActiveSetCheck::not_prepared);
}

TEST(PreparedFeedback, RefusesAFreeInitialState) {
  OcpQp qp = testing::nmpc_shaped_qp();
  qp.initial_state_fixed = false;
  ActiveSetRiccati riccati;
  riccati.setup(qp.dims, kCheckTolerance);
  const ActiveSetPrepareResult prepared = riccati.prepare(qp, OcpQpSolution(qp.dims));
  EXPECT_EQ(prepared.status, ActiveSetStatus::invalid_input);
  EXPECT_EQ(prepared.message, "a free initial state has no affine feedback law");
}

// The general (Eigen::Dynamic) kernel gives the same solution as the fixed-size one: the NMPC
// QP padded with an input that does nothing but cost (10 x 4 has no fixed-size kernel).
TEST(PreparedFeedback, TheGeneralKernelAgreesWithTheFixedSizeOne) {
  const OcpQp base = testing::nmpc_shaped_qp();
  const OcpQpSolution base_guess = interior_point_solution(base);
  OcpQp qp(OcpQpDimensions{base.dims.horizon, base.dims.nx, 4});
  OcpQpSolution guess(qp.dims);
  for (int k = 0; k <= base.dims.horizon; ++k) {
    qp.Q[k] = base.Q[k];
    qp.q[k] = base.q[k];
    guess.x[k] = base_guess.x[k];
    guess.lam_x_lower[k] = base_guess.lam_x_lower[k];
    guess.lam_x_upper[k] = base_guess.lam_x_upper[k];
    if (k == base.dims.horizon) break;
    qp.A[k] = base.A[k];
    qp.b[k] = base.b[k];
    qp.B[k].leftCols(3) = base.B[k];
    qp.S[k].topRows(3) = base.S[k];
    qp.R[k].topLeftCorner(3, 3) = base.R[k];
    guess.u[k].head(3) = base_guess.u[k];
    qp.u_lower[k].head(3) = base.u_lower[k];
    qp.u_upper[k].head(3) = base.u_upper[k];
    guess.lam_u_lower[k].head(3) = base_guess.lam_u_lower[k];
    guess.lam_u_upper[k].head(3) = base_guess.lam_u_upper[k];
  }
  qp.initial_state = base.initial_state;
  const Prepared general = prepare_and_roll_out(qp, guess);
  const Prepared fixed = prepare_and_roll_out(base, base_guess);
  ASSERT_TRUE(general.checked.accepted()) << general.checked.message;
  ASSERT_TRUE(fixed.checked.accepted()) << fixed.checked.message;
  for (int k = 0; k < base.dims.horizon; ++k) {
    EXPECT_LT((general.solution.u[k].head(3) - fixed.solution.u[k]).cwiseAbs().maxCoeff(), 1e-10);
    EXPECT_LT(std::abs(general.solution.u[k](3)), 1e-12);
  }
}

TEST(PreparedFeedback, PrepareAndFeedbackAllocateNothing) {
  const OcpQp neighbour = testing::nmpc_shaped_qp();
  const OcpQpSolution guess = interior_point_solution(neighbour);
  const OcpQp qp = with_initial_state_moved(neighbour, 1.0);
  ActiveSetRiccati riccati;
  riccati.setup(qp.dims, kCheckTolerance);
  OcpQpSolution solution(qp.dims);
  const long before = furrow::testing::allocation_count.load();
  const ActiveSetPrepareResult prepared = riccati.prepare(qp, guess);
  const ActiveSetFeedbackResult checked = riccati.feedback(qp, solution);
  const long allocations = furrow::testing::allocation_count.load() - before;
  ASSERT_TRUE(prepared.ready() && checked.accepted()) << "the count must cover a full solve";
  EXPECT_EQ(allocations, 0);
}

// Negative control: the counter sees a dynamic Eigen temporary, so the test above can fail.
TEST(PreparedFeedbackNegativeControl, TheAllocationCounterSeesAnEigenTemporary) {
  EXPECT_GT(furrow::testing::allocations_of_an_eigen_temporary(), 0);
}

}  // namespace
}  // namespace furrow::ocp
