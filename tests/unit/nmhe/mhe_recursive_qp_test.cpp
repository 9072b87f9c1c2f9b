// The prepared MHE recursion (core/ocp MheRecursiveQp) returns the QP's solution: on random QPs
// of the NMHE's shape (window-constant parameter states with identity dynamics, a rank-deficient
// output cost, a positive definite arrival cost) it matches riccati_ipm with and without active
// bounds at the newest node, in the fixed-size and the dynamic kernel, and it declines (for the
// interior point) when an input bound is active.
#include "furrow/ocp/mhe_recursive_qp.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cstdio>
#include <random>

#include "furrow/ocp/qp_solver.hpp"
#include "mhe_random_qp.hpp"

namespace furrow::ocp {
namespace {

using testing::bound_parameters_across;
using testing::kModelStates;
using testing::random_mhe_qp;
using testing::worst_gap;

OcpQpSolution interior_point(const OcpQp& qp) {
  auto solver = make_qp_solver("riccati_ipm");
  QpSolverOptions options;
  options.tolerance = 1e-10;
  options.max_iterations = 100;
  solver->setup(qp.dims, options);
  OcpQpSolution solution(qp.dims);
  const QpSolveReport report = solver->solve(qp, solution);
  EXPECT_TRUE(report.solution_usable) << report.message;
  return solution;
}

struct Outcome {
  MheRecursiveStatus status;
  OcpQpSolution solution;
};

Outcome recursion(const OcpQp& qp, bool expect_fixed_size) {
  auto recursive = make_mhe_recursive_qp(qp.dims);
  EXPECT_EQ(recursive->fixed_size(), expect_fixed_size);
  EXPECT_TRUE(recursive->prepare(qp).solved());
  Outcome outcome{MheRecursiveStatus::not_applicable, OcpQpSolution(qp.dims)};
  outcome.status = recursive->solve(qp, outcome.solution, 1e-9).status;
  return outcome;
}

void check_against_interior_point(int nz, int nw, bool fixed_size) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    OcpQp qp = random_mhe_qp(15, nz, nw, seed);
    const Outcome free = recursion(qp, fixed_size);
    ASSERT_EQ(free.status, MheRecursiveStatus::solved);
    // Unbounded: a linear system solved two ways, agreement to rounding of ~1e3-weighted data.
    const double free_gap = worst_gap(free.solution, interior_point(qp));
    EXPECT_LT(free_gap, 1e-8) << "seed " << seed;
    EXPECT_LT(kkt_residual(qp, free.solution), 1e-8) << "seed " << seed;

    bound_parameters_across(qp, free.solution);
    const Outcome boxed = recursion(qp, fixed_size);
    ASSERT_EQ(boxed.status, MheRecursiveStatus::solved) << "seed " << seed;
    const OcpQpSolution reference = interior_point(qp);
    const double boxed_gap = worst_gap(boxed.solution, reference);
    const int N = qp.dims.horizon;
    std::printf("nz %d nw %d seed %u: gap %.2e free, %.2e boxed; kkt %.2e\n", nz, nw, seed,
                free_gap, boxed_gap, kkt_residual(qp, boxed.solution));
    // The interior point stops at a KKT residual of 1e-10 (complementarity included), which
    // leaves its iterate ~1e-9 from the bound: the two agree to 1e-7 in steps of ~0.1.
    EXPECT_LT(boxed_gap, 1e-7) << "seed " << seed;
    EXPECT_DOUBLE_EQ(boxed.solution.x[N](kModelStates), qp.x_upper[N](kModelStates));
    EXPECT_DOUBLE_EQ(boxed.solution.x[N](kModelStates + 1), qp.x_lower[N](kModelStates + 1));
    EXPECT_GT(boxed.solution.lam_x_upper[N](kModelStates), 0.0);
    EXPECT_GT(boxed.solution.lam_x_lower[N](kModelStates + 1), 0.0);
    // Stationarity and complementarity with the recursion's multipliers.
    EXPECT_LT(kkt_residual(qp, boxed.solution), 1e-8) << "seed " << seed;
  }
}

TEST(MheRecursiveQp, MatchesTheInteriorPointInTheFixedSizeKernel) {
  check_against_interior_point(10, 4, true);
}

TEST(MheRecursiveQp, MatchesTheInteriorPointInTheWindowConstantDrawbarShape) {
  check_against_interior_point(11, 3, true);
}

TEST(MheRecursiveQp, MatchesTheInteriorPointInTheDynamicKernel) {
  check_against_interior_point(9, 2, false);
}

TEST(MheRecursiveQp, LeavesAnActiveInputBoundToTheInteriorPoint) {
  OcpQp qp = random_mhe_qp(15, 10, 4, 7);
  const Outcome free = recursion(qp, true);
  ASSERT_EQ(free.status, MheRecursiveStatus::solved);
  qp.u_upper[3](1) = free.solution.u[3](1) - 0.01;
  EXPECT_EQ(recursion(qp, true).status, MheRecursiveStatus::bound_elsewhere);
}

TEST(MheRecursiveQp, DeclinesACrossTermItDoesNotModel) {
  OcpQp qp = random_mhe_qp(5, 10, 4, 3);
  qp.S[2](0, 0) = 1.0;
  auto recursive = make_mhe_recursive_qp(qp.dims);
  const MheRecursiveResult prepared = recursive->prepare(qp);
  EXPECT_EQ(prepared.status, MheRecursiveStatus::not_applicable);
  EXPECT_EQ(prepared.message, "S_k is not zero");
  OcpQpSolution solution(qp.dims);
  EXPECT_EQ(recursive->solve(qp, solution, 1e-9).status, MheRecursiveStatus::not_applicable);
}

}  // namespace
}  // namespace furrow::ocp
