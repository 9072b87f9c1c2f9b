// QpSolverOptions::max_time_us bounds a solve: once its iterate is usable (its dynamics and
// bounds met) and another iteration would end past the budget, both backends stop with
// max_time_reached and return the iterate with its residual. A budget that runs out before the
// iterate is usable does not stop the solve there: an unusable iterate would fail the tick, and
// the controller would start cold again on the next one, into the same budget (with 60-150 us
// on the figure-8 the NMPC failed 10 ticks in a row and the run ended in a safe stop). A budget
// too small for any second iteration makes the outcome deterministic.

#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>
#include <string>

#include "furrow/ocp/qp_file.hpp"
#include "furrow/ocp/qp_solver.hpp"

namespace furrow::ocp {
namespace {

// Far below one iteration's time: the first iteration runs (always), no second.
constexpr double kNoTimeForASecondIteration_us = 1e-3;

OcpQp shared_qp() {
  QpFileContents contents;
  const QpFileStatus status = read_qp_file(
      std::filesystem::path(FURROW_SOURCE_DIR) / "tests/unit/qp/data/nmpc_offset_start_n200.qp",
      contents);
  EXPECT_TRUE(status.ok) << status.message;
  return contents.qp;
}

QpSolveReport solve(const std::string& backend, const OcpQp& qp, const QpSolverOptions& options,
                    OcpQpSolution& solution) {
  auto solver = make_qp_solver(backend);
  solver->setup(qp.dims, options);
  return solver->solve(qp, solution);
}

class QpTimeBudget : public ::testing::TestWithParam<const char*> {};

TEST_P(QpTimeBudget, AColdStartRunsOnUntilItsIterateIsUsableThenStops) {
  const OcpQp qp = shared_qp();
  QpSolverOptions options;
  options.tolerance = 1e-10;
  options.max_time_us = kNoTimeForASecondIteration_us;
  OcpQpSolution solution(qp.dims);
  const QpSolveReport report = solve(GetParam(), qp, options, solution);
  EXPECT_EQ(report.status, QpStatus::max_time_reached);
  EXPECT_EQ(report.message,
            "time budget (max_time_us) spent before the KKT residual met the tolerance");
  EXPECT_TRUE(report.solution_usable);
  EXPECT_GT(report.iterations, 1);
  const KktResiduals parts = kkt_residuals(qp, solution);
  EXPECT_LE(parts.dynamics, 1e-6);
  EXPECT_LE(parts.bounds, 1e-6);
  EXPECT_NEAR(report.kkt_residual, parts.max(), 1e-9);
  EXPECT_GT(report.kkt_residual, 1e-10);  // stopped by the budget, not converged
}

TEST_P(QpTimeBudget, NegativeControlOneColdIterationIsNotUsable) {
  // What the budget used to return: the iterate after the first step, whose dynamics are not
  // met yet.
  const OcpQp qp = shared_qp();
  QpSolverOptions options;
  options.tolerance = 1e-10;
  options.max_iterations = 1;
  OcpQpSolution solution(qp.dims);
  const QpSolveReport report = solve(GetParam(), qp, options, solution);
  EXPECT_EQ(report.status, QpStatus::max_iterations);
  EXPECT_FALSE(report.solution_usable);
}

TEST_P(QpTimeBudget, AWarmStartNearTheSolutionReturnsAUsableIterate) {
  const OcpQp qp = shared_qp();
  OcpQpSolution solution(qp.dims);
  QpSolverOptions options;
  options.tolerance = 1e-6;
  ASSERT_EQ(solve(GetParam(), qp, options, solution).status, QpStatus::converged);
  // Beyond round-off (the residuals stop near 1e-13): no warm step can converge. sparse_ipm
  // takes a second step to meet its slacks' rows again.
  options.tolerance = 1e-15;
  options.warm_start = true;
  options.max_time_us = kNoTimeForASecondIteration_us;
  const QpSolveReport report = solve(GetParam(), qp, options, solution);
  EXPECT_EQ(report.status, QpStatus::max_time_reached);
  EXPECT_LE(report.iterations, 2);
  EXPECT_TRUE(report.solution_usable);
  EXPECT_LE(kkt_residuals(qp, solution).dynamics, 1e-6);
}

// Negative control: with a budget of 10 s (or none) the same solve converges in 8 iterations.
TEST_P(QpTimeBudget, AGenerousBudgetChangesNothing) {
  const OcpQp qp = shared_qp();
  for (const double budget_us : {0.0, 1e7}) {
    QpSolverOptions options;
    options.tolerance = 1e-10;
    options.max_time_us = budget_us;
    OcpQpSolution solution(qp.dims);
    const QpSolveReport report = solve(GetParam(), qp, options, solution);
    EXPECT_EQ(report.status, QpStatus::converged) << budget_us;
    EXPECT_EQ(report.iterations, 8);
  }
}

INSTANTIATE_TEST_SUITE_P(Backends, QpTimeBudget, ::testing::Values("riccati_ipm", "sparse_ipm"));

TEST(QpTimeBudgetSetup, RefusesANegativeOrNonFiniteBudget) {
  const OcpQpDimensions dims{5, 2, 1};
  for (const double budget_us : {-1.0, std::numeric_limits<double>::infinity()}) {
    QpSolverOptions options;
    options.max_time_us = budget_us;
    auto solver = make_qp_solver("riccati_ipm");
    try {
      solver->setup(dims, options);
      FAIL() << "accepted max_time_us = " << budget_us;
    } catch (const std::invalid_argument& error) {
      EXPECT_STREQ(error.what(), "QpSolverOptions::max_time_us must be finite and >= 0");
    }
  }
  EXPECT_EQ(qp_status_name(QpStatus::max_time_reached), "max_time_reached");
}

}  // namespace
}  // namespace furrow::ocp
