// SplitCondensedQp: finds the independent blocks of a parametric condensed QP and its solution
// and multipliers are those of the whole QP solved in one piece.

#include "furrow/lmpc/split_condensed_qp.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>
#include <stdexcept>

namespace furrow::lmpc {
namespace {

/// Three blocks interleaved over 9 variables (variable i in block i % 3), 12 rows, each row on
/// the variables of one block; H positive definite per block.
struct InterleavedQp {
  Eigen::MatrixXd hessian = Eigen::MatrixXd::Zero(9, 9);
  Eigen::MatrixXd constraints = Eigen::MatrixXd::Zero(12, 9);
  Eigen::MatrixXd gradient_map;
  Eigen::MatrixXd offset_map;
  Eigen::VectorXd lower, upper;
};

InterleavedQp interleaved_qp(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  InterleavedQp qp;
  for (int b = 0; b < 3; ++b) {
    Eigen::Matrix3d l;
    for (int i = 0; i < 9; ++i) l(i % 3, i / 3) = uni(rng);
    const Eigen::Matrix3d h = l * l.transpose() + Eigen::Matrix3d::Identity();
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) qp.hessian(3 * i + b, 3 * j + b) = h(i, j);
  }
  for (int r = 0; r < 12; ++r)
    for (int i = 0; i < 3; ++i) qp.constraints(r, 3 * i + r % 3) = uni(rng);
  qp.gradient_map = Eigen::MatrixXd::Random(9, 4) * 3.0;
  qp.offset_map = Eigen::MatrixXd::Random(12, 4) * 0.5;
  qp.lower = Eigen::VectorXd::Constant(12, -0.3);
  qp.upper = Eigen::VectorXd::Constant(12, 0.4);
  return qp;
}

TEST(SplitCondensedQp, SolvesEachIndependentBlockToTheWholeQpsOptimum) {
  const InterleavedQp qp = interleaved_qp(4);
  SplitCondensedQp split(qp.hessian, qp.constraints, qp.gradient_map, qp.offset_map, qp.lower,
                         qp.upper, {});
  EXPECT_EQ(split.blocks(), 3);
  ocp::CondensedActiveSetQp whole;
  whole.setup(qp.hessian, qp.constraints, {});
  int active = 0;
  for (unsigned k = 0; k < 10; ++k) {
    const Eigen::VectorXd p = Eigen::VectorXd::Random(4);
    const ocp::QpSolveReport report = split.solve(p, ocp::ActiveSetStart::working_set);
    ASSERT_EQ(report.status, ocp::QpStatus::converged) << report.message;
    const Eigen::VectorXd g = qp.gradient_map * p;
    const Eigen::VectorXd offset = qp.offset_map * p;
    const Eigen::VectorXd lower = qp.lower - offset, upper = qp.upper - offset;
    ASSERT_EQ(whole.solve(g, lower, upper, ocp::ActiveSetStart::cold).status,
              ocp::QpStatus::converged);
    // Both at a 1e-9 KKT residual of the same strictly convex QP (H >= I): 1e-8.
    EXPECT_LE((split.solution() - whole.solution()).cwiseAbs().maxCoeff(), 1e-8);
    EXPECT_LE((split.multipliers() - whole.multipliers()).cwiseAbs().maxCoeff(), 1e-8);
    EXPECT_EQ(split.active_count(), static_cast<int>(whole.active_set().size()));
    active += split.active_count();
    split.shift_working_sets(0);  // The same rows next time.
  }
  EXPECT_GT(active, 10);  // The bounds bind: the blocks' active sets are exercised.
}

TEST(SplitCondensedQp, OneCouplingRowJoinsTwoBlocks) {
  InterleavedQp qp = interleaved_qp(5);
  qp.constraints(0, 1) = 0.5;  // Row 0 was on block 0 only; now also on variable 1 (block 1).
  const SplitCondensedQp split(qp.hessian, qp.constraints, qp.gradient_map, qp.offset_map, qp.lower,
                               qp.upper, {});
  EXPECT_EQ(split.blocks(), 2);
}

TEST(SplitCondensedQp, RejectsAZeroConstraintRow) {
  InterleavedQp qp = interleaved_qp(6);
  qp.constraints.row(7).setZero();
  try {
    SplitCondensedQp split(qp.hessian, qp.constraints, qp.gradient_map, qp.offset_map, qp.lower,
                           qp.upper, {});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& error) {
    EXPECT_STREQ(error.what(), "split condensed QP: constraint row 7 is zero");
  }
}

}  // namespace
}  // namespace furrow::lmpc
