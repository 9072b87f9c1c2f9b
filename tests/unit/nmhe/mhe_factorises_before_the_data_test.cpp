// The MHE recursion's factorisations need the newest terms' weights but not their data:
// MheRecursiveQp prepared and factorised on a QP whose newest gradients (q_N, r_{N-1}) are still
// placeholders, then given the real ones, returns from solve_newest() the QP's node N and interval
// N-1 and from complete() its whole solution, the same as solve() on the final QP and within the
// interior point's accuracy of the yardstick, with and without active bounds at node N. A
// negative control changes node N's Hessian after its factorisation: the result moves.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "../../support/interior_point_yardstick.hpp"
#include "furrow/ocp/mhe_recursive_qp.hpp"
#include "mhe_random_qp.hpp"

namespace furrow::ocp {
namespace {

using testing::bound_parameters_across;
using testing::random_mhe_qp;
using testing::worst_gap;

/// The final QP with other (random) newest gradients: what the preparation sees.
OcpQp with_placeholder_data(const OcpQp& qp, unsigned seed) {
  std::mt19937_64 random(seed + 100);
  std::normal_distribution<double> normal(0.0, 1.0);
  OcpQp placeholder = qp;
  const int N = qp.dims.horizon;
  for (Eigen::Index i = 0; i < placeholder.q[N].size(); ++i)
    placeholder.q[N](i) = 50 * normal(random);
  for (Eigen::Index i = 0; i < placeholder.r[N - 1].size(); ++i) {
    placeholder.r[N - 1](i) = 10 * normal(random);
  }
  return placeholder;
}

struct Split {
  MheRecursiveStatus newest = MheRecursiveStatus::not_applicable;
  MheRecursiveStatus completed = MheRecursiveStatus::not_applicable;
  Eigen::VectorXd newest_state;  ///< x[N] as solve_newest() left it.
  Eigen::VectorXd newest_input;  ///< u[N-1].
  OcpQpSolution solution;
};

/// Prepared and factorised on `prepared`, solved on `final_qp`.
Split split_solve(const OcpQp& prepared, const OcpQp& final_qp) {
  auto recursion = make_mhe_recursive_qp(final_qp.dims);
  Split split;
  split.solution = OcpQpSolution(final_qp.dims);
  if (!recursion->prepare(prepared).solved()) return split;
  if (!recursion->factor_newest_interval(prepared).solved()) return split;
  if (!recursion->factor_newest_node(prepared).solved()) return split;
  const int N = final_qp.dims.horizon;
  split.newest = recursion->solve_newest(final_qp, split.solution, 1e-9).status;
  split.newest_state = split.solution.x[N];
  split.newest_input = split.solution.u[N - 1];
  split.completed = recursion->complete(final_qp, split.solution, 1e-9).status;
  return split;
}

OcpQpSolution one_shot(const OcpQp& qp) {
  auto recursion = make_mhe_recursive_qp(qp.dims);
  OcpQpSolution solution(qp.dims);
  EXPECT_TRUE(recursion->prepare(qp).solved());
  EXPECT_TRUE(recursion->solve(qp, solution, 1e-9).solved());
  return solution;
}

void check_split(int nz, int nw) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    for (bool boxed : {false, true}) {
      OcpQp qp = random_mhe_qp(15, nz, nw, seed);
      if (boxed) bound_parameters_across(qp, one_shot(qp));
      const int N = qp.dims.horizon;
      const Split split = split_solve(with_placeholder_data(qp, seed), qp);
      ASSERT_EQ(split.newest, MheRecursiveStatus::solved) << "seed " << seed;
      ASSERT_EQ(split.completed, MheRecursiveStatus::solved) << "seed " << seed;
      const OcpQpSolution reference = one_shot(qp);
      const OcpQpSolution yardstick = furrow::testing::interior_point_solution(qp);
      const double newest_gap = std::max((split.newest_state - reference.x[N]).norm(),
                                         (split.newest_input - reference.u[N - 1]).norm());
      const double window_gap = worst_gap(split.solution, reference);
      const double yardstick_gap = worst_gap(split.solution, yardstick);
      std::printf("nz %d nw %d seed %u %s: newest %.2e, window %.2e, yardstick %.2e\n", nz, nw,
                  seed, boxed ? "boxed" : "free", newest_gap, window_gap, yardstick_gap);
      // The same operations on the same data: equal to the last bit (1e-12 for rounding).
      EXPECT_LE(newest_gap, 1e-12) << "seed " << seed;
      EXPECT_LE(window_gap, 1e-12) << "seed " << seed;
      EXPECT_EQ(split.solution.x[N], split.newest_state);
      // The interior point stops at a KKT residual of 1e-11; measured gaps 1e-14 .. 6e-12 in
      // steps of ~0.1.
      EXPECT_LT(yardstick_gap, 1e-9) << "seed " << seed;
      EXPECT_LT(kkt_residual(qp, split.solution), 1e-8) << "seed " << seed;
    }
  }
}

TEST(MheFactorisesBeforeTheData, InTheLinkYawShape) {
  check_split(10, 3);
}

TEST(MheFactorisesBeforeTheData, InTheIntervalDrawbarShape) {
  check_split(10, 4);
}

TEST(MheFactorisesBeforeTheData, InTheWindowConstantDrawbarShape) {
  check_split(11, 3);
}

TEST(MheFactorisesBeforeTheData, InTheDynamicKernel) {
  check_split(9, 2);
}

TEST(MheFactorisesBeforeTheDataNegativeControl, AHessianChangedAfterItsFactorisationIsSeen) {
  const OcpQp qp = random_mhe_qp(15, 10, 3, 3);
  OcpQp changed = qp;
  changed.Q[15] *= 2.0;  // A GNSS fix refused after the preparation, say, but not refactorised.
  const Split stale = split_solve(qp, changed);
  ASSERT_EQ(stale.newest, MheRecursiveStatus::solved);
  const double gap = (stale.newest_state - one_shot(changed).x[15]).norm();
  std::printf("stale factorisation: newest gap %.2e\n", gap);
  EXPECT_GT(gap, 1e-4);
}

}  // namespace
}  // namespace furrow::ocp
