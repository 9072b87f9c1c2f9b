// riccati_ipm and sparse_ipm are independent implementations: on the same QP their solutions
// must agree, which cross-checks both.

#include <gtest/gtest.h>

#include "furrow/ocp/qp_solver.hpp"
#include "qp_test_problems.hpp"

namespace furrow::ocp {
namespace {

using testing::max_primal_difference;

// Both stop at kkt_residual <= 1e-8; for these strongly convex QPs (stage Hessians >= 0.05 I,
// or R = 7 I in the NMPC QP) that pins x and u to well under 1e-6, the bound asserted.
constexpr double kAgreement = 1e-6;

void expect_agreement(const OcpQp& qp) {
  auto riccati = make_qp_solver("riccati_ipm");
  auto sparse = make_qp_solver("sparse_ipm");
  riccati->setup(qp.dims, {});
  sparse->setup(qp.dims, {});
  OcpQpSolution a(qp.dims), b(qp.dims);
  const QpSolveReport ra = riccati->solve(qp, a);
  const QpSolveReport rb = sparse->solve(qp, b);
  ASSERT_EQ(ra.status, QpStatus::converged) << ra.message;
  ASSERT_EQ(rb.status, QpStatus::converged) << rb.message;
  EXPECT_LE(max_primal_difference(a, b), kAgreement);
  EXPECT_NEAR(ra.objective, rb.objective, 1e-6 * (1.0 + std::abs(ra.objective)));
}

TEST(QpBackends, AgreeOnTheNmpcShapedQp) {
  expect_agreement(testing::nmpc_shaped_qp());
}

TEST(QpBackends, AgreeOnTheNmpcShapedQpOverLongHorizons) {
  for (const int horizon : {40, 120}) {
    SCOPED_TRACE(horizon);
    expect_agreement(testing::nmpc_shaped_qp(horizon));
  }
}

TEST(QpBackends, AgreeOnSeededRandomQps) {
  // The last four are the fixed-size kernels' shapes (NMPC, NMHE twice, LMPC).
  const OcpQpDimensions shapes[] = {{3, 2, 1},   {10, 5, 2},  {25, 7, 3}, {15, 10, 3},
                                    {15, 10, 4}, {15, 11, 3}, {15, 12, 4}};
  unsigned seed = 100;
  for (const auto& d : shapes) {
    for (const bool fixed : {true, false}) {
      SCOPED_TRACE(::testing::Message()
                   << "N=" << d.horizon << " nx=" << d.nx << " fixed=" << fixed);
      expect_agreement(testing::random_qp(d, ++seed, {true, true, fixed}));
    }
  }
}

}  // namespace
}  // namespace furrow::ocp
