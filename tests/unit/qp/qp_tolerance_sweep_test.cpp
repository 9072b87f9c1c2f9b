// Both backends converge to every tolerance from 1e-6 to 1e-10 on QPs recorded from the nmpc
// controller in closed loop: the three offset-start QPs (N = 15, 100, 200) on which riccati_ipm
// used to fail with numerical_error at 1e-10, 1e-9 and 1e-8, and a closed-loop sequence
// recorded by qp.record_file. Converged means the status and the independently measured
// kkt_residual().

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "furrow/ocp/qp_file.hpp"
#include "furrow/ocp/qp_solver.hpp"

namespace furrow::ocp {
namespace {

const std::filesystem::path kData = std::filesystem::path(FURROW_SOURCE_DIR) / "tests/unit/qp/data";
constexpr double kTolerances[] = {1e-6, 1e-7, 1e-8, 1e-9, 1e-10};
// The regressions were recorded with 30 iterations allowed; a converging solve needs 6 to 10.
constexpr int kMaxIterations = 30;

QpFileContents read(const std::string& name) {
  QpFileContents contents;
  const QpFileStatus status = read_qp_file(kData / name, contents);
  EXPECT_TRUE(status.ok) << status.message;
  return contents;
}

struct SweepPoint {
  QpSolveReport report;
  double measured_kkt = 0.0;  ///< kkt_residual() of the returned solution.
};

SweepPoint solve_at(const std::string& backend, const OcpQp& qp, double tolerance) {
  auto solver = make_qp_solver(backend);
  QpSolverOptions options;
  options.tolerance = tolerance;
  options.max_iterations = kMaxIterations;
  solver->setup(qp.dims, options);
  OcpQpSolution solution(qp.dims);
  SweepPoint point;
  point.report = solver->solve(qp, solution);
  point.measured_kkt = kkt_residual(qp, solution);
  return point;
}

/// `iterations`: the most a solve may take (cold start).
void expect_converges_at_every_tolerance(const std::string& backend, const OcpQp& qp,
                                         int iterations) {
  for (const double tolerance : kTolerances) {
    SCOPED_TRACE(backend + " at tolerance " + std::to_string(tolerance));
    const SweepPoint point = solve_at(backend, qp, tolerance);
    // The figures docs/qp-solvers.md quotes.
    std::printf("%s N=%d tolerance %.0e: %s, %d iterations, kkt_residual %.2g\n", backend.c_str(),
                qp.dims.horizon, tolerance,
                std::string(qp_status_name(point.report.status)).c_str(), point.report.iterations,
                point.measured_kkt);
    EXPECT_EQ(point.report.status, QpStatus::converged) << point.report.message;
    EXPECT_TRUE(point.report.solution_usable);
    EXPECT_LE(point.report.kkt_residual, tolerance);
    EXPECT_LE(point.measured_kkt, tolerance);
    EXPECT_LE(point.report.iterations, iterations);
  }
}

class SharedRegressionQp : public ::testing::TestWithParam<const char*> {};

TEST_P(SharedRegressionQp, RiccatiIpmConvergesFrom1e6To1e10) {
  const QpFileContents contents = read(GetParam());
  expect_converges_at_every_tolerance("riccati_ipm", contents.qp, 12);
}

TEST_P(SharedRegressionQp, SparseIpmConvergesFrom1e6To1e10) {
  const QpFileContents contents = read(GetParam());
  expect_converges_at_every_tolerance("sparse_ipm", contents.qp, 12);
}

INSTANTIATE_TEST_SUITE_P(OffsetStart, SharedRegressionQp,
                         ::testing::Values("nmpc_offset_start_n15.qp", "nmpc_offset_start_n100.qp",
                                           "nmpc_offset_start_n200.qp"));

// 16 QPs (nx 13, nu 3) of the default scenario (configs/ekf_nmpc.toml, 907 ticks), every 60th
// tick's, recorded
// by the controller itself: furrow run configs/ekf_nmpc.toml --set
// controller.qp.record_file=nmpc_closed_loop_ekf_nmpc.qps --set controller.qp.record_every=60
class RecordedClosedLoop : public ::testing::TestWithParam<const char*> {};

TEST_P(RecordedClosedLoop, EveryQpConvergesFrom1e6To1e10) {
  std::vector<QpFileContents> sequence;
  const QpFileStatus status =
      read_qp_sequence_file(kData / "nmpc_closed_loop_ekf_nmpc.qps", sequence);
  ASSERT_TRUE(status.ok) << status.message;
  ASSERT_EQ(sequence.size(), 16u);
  for (std::size_t i = 0; i < sequence.size(); ++i) {
    SCOPED_TRACE("QP " + std::to_string(i) + " of the sequence");
    // Cold starts: the QPs where the active set changes take 11 or 12 iterations at 1e-10,
    // the others 4 to 9.
    expect_converges_at_every_tolerance(GetParam(), sequence[i].qp, 20);
  }
}

INSTANTIATE_TEST_SUITE_P(Backends, RecordedClosedLoop,
                         ::testing::Values("riccati_ipm", "sparse_ipm"));

// Negative control: the check above can fail. The solution stored with each QP is the one
// riccati_ipm returned in the loop at the controller's tolerance (1e-6); measured against the
// sweep's tightest tolerance it is far off.
TEST(SharedRegressionQpControl, TheStoredLoopSolutionsMissTheTightestTolerance) {
  for (const char* name :
       {"nmpc_offset_start_n15.qp", "nmpc_offset_start_n100.qp", "nmpc_offset_start_n200.qp"}) {
    SCOPED_TRACE(name);
    const QpFileContents contents = read(name);
    ASSERT_TRUE(contents.solution.has_value());
    EXPECT_GT(kkt_residual(contents.qp, *contents.solution), 1e-10);
  }
}

// Negative control of the status: three iterations cannot reach 1e-10, and the sweep's
// converged-and-measured checks would see it.
TEST(SharedRegressionQpControl, ThreeIterationsStopAtTheLimitAboveTheTolerance) {
  const QpFileContents contents = read("nmpc_offset_start_n15.qp");
  for (const char* backend : {"riccati_ipm", "sparse_ipm"}) {
    SCOPED_TRACE(backend);
    auto solver = make_qp_solver(backend);
    QpSolverOptions options;
    options.tolerance = 1e-10;
    options.max_iterations = 3;
    solver->setup(contents.qp.dims, options);
    OcpQpSolution solution(contents.qp.dims);
    const QpSolveReport report = solver->solve(contents.qp, solution);
    EXPECT_EQ(report.status, QpStatus::max_iterations);
    EXPECT_GT(kkt_residual(contents.qp, solution), 1e-10);
  }
}

}  // namespace
}  // namespace furrow::ocp
