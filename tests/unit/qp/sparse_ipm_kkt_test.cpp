// sparse_ipm's KKT matrix has the size and pattern the stacked OCP QP implies, and CHOLMOD's
// factor of it stays banded (fill linear in N).

#include <gtest/gtest.h>

#include "furrow/ocp/sparse_ipm.hpp"

namespace furrow::ocp {
namespace {

/// Stored (lower-triangle) nonzeros of the x_0-fixed KKT matrix, counted block by block.
long expected_kkt_nonzeros(const OcpQpDimensions& d) {
  const long n = d.horizon, nx = d.nx, nu = d.nu;
  const long q_lower = nx * (nx + 1) / 2, r_lower = nu * (nu + 1) / 2;
  const long hessian = r_lower + (n - 1) * (q_lower + nu * nx + r_lower) + q_lower;
  const long dynamics = (n - 1) * nx * nx + n * nx * nu + n * nx;
  return hessian + dynamics + n * nx;  // + the -delta diagonal of the dual block.
}

TEST(SparseIpmKkt, HasTheStackedSizeAndBlockPattern) {
  for (const OcpQpDimensions d : {OcpQpDimensions{15, 10, 3}, OcpQpDimensions{40, 6, 2}}) {
    SparseIpmSolver solver;
    solver.setup(d, {});
    const auto stats = solver.kkt_statistics();
    EXPECT_EQ(stats.dimension, 2L * d.horizon * d.nx + d.horizon * d.nu);
    EXPECT_EQ(stats.matrix_nonzeros, expected_kkt_nonzeros(d));
    EXPECT_GE(stats.factor_nonzeros, stats.matrix_nonzeros);
  }
}

TEST(SparseIpmKkt, FactorFillGrowsLinearlyInTheHorizon) {
  SparseIpmSolver short_horizon, long_horizon;
  short_horizon.setup({20, 10, 3}, {});
  long_horizon.setup({80, 10, 3}, {});
  const double ratio = static_cast<double>(long_horizon.kkt_statistics().factor_nonzeros) /
                       static_cast<double>(short_horizon.kkt_statistics().factor_nonzeros);
  // 4 times the stages: a banded ordering gives about 4 times the fill (a little less, as the
  // first and last stages are lighter); a dense factor would give 16.
  EXPECT_GT(ratio, 3.5);
  EXPECT_LT(ratio, 4.5);
}

}  // namespace
}  // namespace furrow::ocp
