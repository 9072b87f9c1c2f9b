// The OcpQpSolver contract, checked for every backend: convergence to the KKT yardstick,
// bounds, an independent dense reference, statuses, warm start.

#include "furrow/ocp/qp_solver.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>

#include "furrow/ocp/riccati_ipm.hpp"
#include "qp_test_problems.hpp"

namespace furrow::ocp {
namespace {

using testing::max_primal_difference;
using testing::nmpc_shaped_qp;
using testing::random_qp;
using testing::RandomQpOptions;

// Every backend stops at kkt_residual <= tolerance (1e-8, absolute max-norm); the tests assert
// exactly that bound, which the solvers check on the returned solution.
constexpr double kTolerance = 1e-8;

/// Largest violation of the QP's bounds by the solution (x_0 skipped when it is fixed).
double bound_violation(const OcpQp& qp, const OcpQpSolution& s) {
  double worst = 0.0;
  for (int k = 0; k <= qp.dims.horizon; ++k) {
    if (!(k == 0 && qp.initial_state_fixed)) {
      worst = std::max(worst, (qp.x_lower[k] - s.x[k]).maxCoeff());
      worst = std::max(worst, (s.x[k] - qp.x_upper[k]).maxCoeff());
    }
    if (k < qp.dims.horizon && qp.dims.nu > 0) {
      worst = std::max(worst, (qp.u_lower[k] - s.u[k]).maxCoeff());
      worst = std::max(worst, (s.u[k] - qp.u_upper[k]).maxCoeff());
    }
  }
  return worst;
}

/// Number of bounds whose multiplier exceeds 1e-6: evidence that the bounds shape the solution.
int active_bounds(const OcpQpSolution& s) {
  int count = 0;
  for (const auto* blocks : {&s.lam_x_lower, &s.lam_x_upper, &s.lam_u_lower, &s.lam_u_upper}) {
    for (const auto& v : *blocks) count += static_cast<int>((v.array() > 1e-6).count());
  }
  return count;
}

/// Independent reference for a QP without inequality bounds: the equality-constrained KKT
/// system [H C'; C 0] [z; nu] = [-g; -e] assembled densely and solved by full-pivot LU, with
/// z = (x_0..x_N, u_0..u_{N-1}) and x_0 = initial_state as a constraint when fixed.
OcpQpSolution dense_reference(const OcpQp& qp) {
  const auto& d = qp.dims;
  const int nxs = (d.horizon + 1) * d.nx;
  const int nz = nxs + d.horizon * d.nu;
  const int nc = d.horizon * d.nx + (qp.initial_state_fixed ? d.nx : 0);
  Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(nz + nc, nz + nc);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(nz + nc);
  auto xi = [&](int k) { return k * d.nx; };
  auto ui = [&](int k) { return nxs + k * d.nu; };
  for (int k = 0; k <= d.horizon; ++k) {
    kkt.block(xi(k), xi(k), d.nx, d.nx) = qp.Q[k];
    rhs.segment(xi(k), d.nx) = -qp.q[k];
    if (k == d.horizon) break;
    kkt.block(ui(k), xi(k), d.nu, d.nx) = qp.S[k];
    kkt.block(xi(k), ui(k), d.nx, d.nu) = qp.S[k].transpose();
    kkt.block(ui(k), ui(k), d.nu, d.nu) = qp.R[k];
    rhs.segment(ui(k), d.nu) = -qp.r[k];
    const int row = nz + k * d.nx;
    kkt.block(row, xi(k), d.nx, d.nx) = qp.A[k];
    kkt.block(row, ui(k), d.nx, d.nu) = qp.B[k];
    kkt.block(row, xi(k + 1), d.nx, d.nx) = -Eigen::MatrixXd::Identity(d.nx, d.nx);
    rhs.segment(row, d.nx) = -qp.b[k];
  }
  if (qp.initial_state_fixed) {
    const int row = nz + d.horizon * d.nx;
    kkt.block(row, 0, d.nx, d.nx) = Eigen::MatrixXd::Identity(d.nx, d.nx);
    rhs.segment(row, d.nx) = qp.initial_state;
  }
  const Eigen::MatrixXd constraints = kkt.bottomLeftCorner(nc, nz);
  kkt.topRightCorner(nz, nc) = constraints.transpose();
  const Eigen::VectorXd sol = kkt.fullPivLu().solve(rhs);
  OcpQpSolution out(d);
  for (int k = 0; k <= d.horizon; ++k) {
    out.x[k] = sol.segment(xi(k), d.nx);
    if (k == d.horizon) break;
    out.u[k] = sol.segment(ui(k), d.nu);
    out.pi[k] = sol.segment(nz + k * d.nx, d.nx);
  }
  // Constraint x_0 - initial_state with multiplier nu_0; our convention is lam_initial = -nu_0.
  if (qp.initial_state_fixed) out.lam_initial = -sol.segment(nz + d.horizon * d.nx, d.nx);
  return out;
}

class QpSolverContract : public ::testing::TestWithParam<const char*> {
 protected:
  std::unique_ptr<OcpQpSolver> make(const OcpQpDimensions& d, QpSolverOptions options = {}) {
    auto solver = make_qp_solver(GetParam());
    EXPECT_NE(solver, nullptr);
    solver->setup(d, options);
    return solver;
  }
};

TEST_P(QpSolverContract, ConvergesOnSeededRandomQpsWithActiveBounds) {
  const OcpQpDimensions shapes[] = {{1, 2, 1}, {5, 4, 2}, {12, 6, 3}, {20, 3, 1}, {30, 8, 4}};
  unsigned seed = 1;
  for (const auto& d : shapes) {
    for (int repeat = 0; repeat < 3; ++repeat, ++seed) {
      const OcpQp qp = random_qp(d, seed);
      auto solver = make(d);
      OcpQpSolution solution(d);
      const QpSolveReport report = solver->solve(qp, solution);
      SCOPED_TRACE(::testing::Message() << "N=" << d.horizon << " nx=" << d.nx << " nu=" << d.nu
                                        << " seed=" << seed << ": " << report.message);
      ASSERT_EQ(report.status, QpStatus::converged);
      EXPECT_TRUE(report.solution_usable);
      EXPECT_LE(kkt_residual(qp, solution), kTolerance);
      // The backend may measure the residual on its own copy of the data, summing in another
      // order: the same figure up to round-off.
      EXPECT_NEAR(report.kkt_residual, kkt_residual(qp, solution), 1e-14);
      EXPECT_LE(bound_violation(qp, solution), kTolerance);
      EXPECT_NEAR(report.objective, qp_objective(qp, solution), 1e-12);
      EXPECT_LE(report.iterations, 30);
      if (d.horizon >= 5) EXPECT_GT(active_bounds(solution), 0);
    }
  }
}

TEST_P(QpSolverContract, ConvergesOnTheNmpcShapedQpWithInputBoundsActive) {
  const OcpQp qp = nmpc_shaped_qp();
  auto solver = make(qp.dims);
  OcpQpSolution solution(qp.dims);
  const QpSolveReport report = solver->solve(qp, solution);
  ASSERT_EQ(report.status, QpStatus::converged) << report.message;
  EXPECT_LE(kkt_residual(qp, solution), kTolerance);
  // Data up to 1e2 (the hydrostat's per cent): round-off of a few 1e-14.
  EXPECT_NEAR(report.kkt_residual, kkt_residual(qp, solution), 1e-12);
  EXPECT_NEAR(report.objective, qp_objective(qp, solution), 1e-12 * std::abs(report.objective));
  EXPECT_LE(bound_violation(qp, solution), kTolerance);
  EXPECT_GT(active_bounds(solution), 0);
  // 0.8 m beside and 0.15 rad off the reference, the tractor steers at its -35 deg stop for the
  // first samples (the solution holds it there for k = 1..6), with a positive multiplier.
  EXPECT_NEAR(solution.u[2][0], -35.0 * M_PI / 180.0, 1e-7);
  EXPECT_GT(solution.lam_u_lower[2][0], 1e-3);
}

TEST_P(QpSolverContract, UnconstrainedQpMatchesTheDenseKktSolution) {
  for (const bool fixed : {true, false}) {
    const OcpQpDimensions d{8, 5, 2};
    const OcpQp qp = random_qp(d, 77, {false, false, fixed});
    auto solver = make(d);
    OcpQpSolution solution(d);
    const QpSolveReport report = solver->solve(qp, solution);
    ASSERT_EQ(report.status, QpStatus::converged) << report.message;
    EXPECT_EQ(report.iterations, 1);  // One Newton step solves an equality-constrained QP.
    const OcpQpSolution reference = dense_reference(qp);
    // Both are direct solves of one linear system (one Newton step is exact here), so they differ
    // by round-off times the KKT condition number (below 1e4 for these data): 1e-9 is generous.
    EXPECT_LE(kkt_residual(qp, reference), 1e-10);
    EXPECT_LE(max_primal_difference(solution, reference), 1e-9);
    for (int k = 0; k < d.horizon; ++k) {
      EXPECT_LE((solution.pi[k] - reference.pi[k]).cwiseAbs().maxCoeff(), 1e-9) << "k=" << k;
    }
    EXPECT_LE((solution.lam_initial - reference.lam_initial).cwiseAbs().maxCoeff(), 1e-9);
  }
}

// riccati_ipm's compile-time kernel takes the products with A's unit columns and with its
// columns that equal B's from products it has already formed, and skips S = 0 and Q's zero
// off-diagonal: one Newton step must still solve the unconstrained QP exactly, with and
// without that structure in the cost, and the bounded QP must converge.
TEST_P(QpSolverContract, SolvesTheRtiInputRateQpExactly) {
  for (const bool cross_terms : {false, true}) {
    SCOPED_TRACE(::testing::Message() << "cross terms: " << cross_terms);
    for (unsigned seed = 1; seed <= 3; ++seed) {
      const OcpQp free = testing::input_rate_qp(seed, {false, cross_terms});
      auto solver = make(free.dims);
      OcpQpSolution solution(free.dims);
      QpSolveReport report = solver->solve(free, solution);
      ASSERT_EQ(report.status, QpStatus::converged) << report.message;
      EXPECT_EQ(report.iterations, 1);
      EXPECT_LE(max_primal_difference(solution, dense_reference(free)), 1e-9);

      const OcpQp bounded = testing::input_rate_qp(seed, {true, cross_terms});
      report = solver->solve(bounded, solution);
      ASSERT_EQ(report.status, QpStatus::converged) << report.message;
      EXPECT_LE(kkt_residual(bounded, solution), kTolerance);
      EXPECT_LE(bound_violation(bounded, solution), kTolerance);
      EXPECT_GT(active_bounds(solution), 0);
      EXPECT_LE(report.iterations, 20);  // 6 to 9 measured on both backends.
    }
  }
}

TEST_P(QpSolverContract, FreeInitialStateRespectsItsBounds) {
  const OcpQpDimensions d{10, 4, 2};
  OcpQp qp = random_qp(d, 5, {true, true, false});
  auto solver = make(d);
  OcpQpSolution solution(d);
  const QpSolveReport report = solver->solve(qp, solution);
  ASSERT_EQ(report.status, QpStatus::converged) << report.message;
  EXPECT_LE(kkt_residual(qp, solution), kTolerance);
  EXPECT_LE(bound_violation(qp, solution), kTolerance);
  EXPECT_EQ(solution.lam_initial.cwiseAbs().maxCoeff(), 0.0);
}

TEST_P(QpSolverContract, SolvesAQpWithoutInputsAndAFreeInitialState) {
  // An estimator's shape: the arrival state is the decision variable, no inputs at all.
  const OcpQpDimensions d{10, 4, 0};
  const OcpQp qp = random_qp(d, 31, {false, true, false});
  auto solver = make(d);
  OcpQpSolution solution(d);
  const QpSolveReport report = solver->solve(qp, solution);
  ASSERT_EQ(report.status, QpStatus::converged) << report.message;
  EXPECT_LE(kkt_residual(qp, solution), kTolerance);
  EXPECT_LE(bound_violation(qp, solution), kTolerance);
}

TEST_P(QpSolverContract, HandlesSemidefiniteStateWeightsWithZeroRows) {
  const OcpQpDimensions d{12, 5, 2};
  OcpQp qp = random_qp(d, 9, {true, false, true});
  for (int k = 0; k <= d.horizon; ++k) {
    qp.Q[k].setZero();
    qp.Q[k].diagonal() << 1.0, 0.0, 2.0, 0.0, 0.0;
    if (k < d.horizon) qp.S[k].setZero();
  }
  auto solver = make(d);
  OcpQpSolution solution(d);
  const QpSolveReport report = solver->solve(qp, solution);
  ASSERT_EQ(report.status, QpStatus::converged) << report.message;
  EXPECT_LE(kkt_residual(qp, solution), kTolerance);
}

TEST_P(QpSolverContract, BoundsMayChangeBetweenSolvesIncludingWhichAreInfinite) {
  const OcpQpDimensions d{10, 4, 2};
  OcpQp qp = random_qp(d, 21);
  auto solver = make(d);
  OcpQpSolution solution(d);
  ASSERT_EQ(solver->solve(qp, solution).status, QpStatus::converged);
  for (int k = 0; k < d.horizon; ++k) {
    qp.u_lower[k][0] = -kInfinity;
    qp.u_upper[k][1] = 0.1;
    qp.x_upper[k + 1][1] = 0.5;
  }
  const QpSolveReport report = solver->solve(qp, solution);
  ASSERT_EQ(report.status, QpStatus::converged) << report.message;
  EXPECT_LE(kkt_residual(qp, solution), kTolerance);
  EXPECT_LE(bound_violation(qp, solution), kTolerance);
  for (int k = 0; k < d.horizon; ++k) EXPECT_EQ(solution.lam_u_lower[k][0], 0.0);
}

// Shapes of riccati_ipm's general kernel and of its compile-time NMPC kernel (nx = 10, nu = 3),
// which check the data as they load them.
constexpr OcpQpDimensions kCheckedShapes[] = {{6, 3, 2}, {6, 10, 3}};

TEST_P(QpSolverContract, ReportsLowerAboveUpperAsInfeasible) {
  for (const OcpQpDimensions& d : kCheckedShapes) {
    SCOPED_TRACE(::testing::Message() << "nx=" << d.nx << " nu=" << d.nu);
    OcpQp qp = random_qp(d, 3);
    qp.u_lower[4][1] = 0.5;
    qp.u_upper[4][1] = 0.2;
    auto solver = make(d);
    OcpQpSolution solution(d);
    const QpSolveReport report = solver->solve(qp, solution);
    EXPECT_EQ(report.status, QpStatus::infeasible);
    EXPECT_EQ(report.message, "a lower bound exceeds its upper bound");
    EXPECT_FALSE(report.solution_usable);
    qp = random_qp(d, 3);
    qp.x_upper[2][0] = -kInfinity;
    EXPECT_EQ(solver->solve(qp, solution).status, QpStatus::infeasible);
    // x_0's bounds do not apply when it is fixed: their disorder is no infeasibility.
    qp = random_qp(d, 3);
    qp.x_lower[0][0] = 1.0;
    qp.x_upper[0][0] = -1.0;
    EXPECT_EQ(solver->solve(qp, solution).status, QpStatus::converged);
  }
}

TEST_P(QpSolverContract, ReportsNanDataAsNonFinite) {
  for (const OcpQpDimensions& d : kCheckedShapes) {
    SCOPED_TRACE(::testing::Message() << "nx=" << d.nx << " nu=" << d.nu);
    auto solver = make(d);
    OcpQpSolution solution(d);
    OcpQp qp = random_qp(d, 4);
    qp.A[3](1, 2) = std::numeric_limits<double>::quiet_NaN();
    QpSolveReport report = solver->solve(qp, solution);
    EXPECT_EQ(report.status, QpStatus::non_finite);
    EXPECT_EQ(report.message, "QP data hold NaN or infinity outside the bounds");
    EXPECT_FALSE(report.solution_usable);
    qp = random_qp(d, 4);
    qp.R[5](1, 1) = -kInfinity;
    EXPECT_EQ(solver->solve(qp, solution).status, QpStatus::non_finite);
    qp = random_qp(d, 4);
    qp.u_lower[0][0] = std::numeric_limits<double>::quiet_NaN();
    report = solver->solve(qp, solution);
    EXPECT_EQ(report.status, QpStatus::non_finite);
    EXPECT_EQ(report.message, "QP bounds hold NaN");
    qp = random_qp(d, 4);
    qp.initial_state[1] = kInfinity;
    EXPECT_EQ(solver->solve(qp, solution).status, QpStatus::non_finite);
    // NaN outranks a disordered bound, as in check_qp_data.
    qp.initial_state[1] = 0.0;
    qp.q[6](0) = std::numeric_limits<double>::quiet_NaN();
    qp.u_lower[4][1] = 0.5;
    qp.u_upper[4][1] = 0.2;
    EXPECT_EQ(solver->solve(qp, solution).status, QpStatus::non_finite);
  }
  EXPECT_EQ(qp_status_name(QpStatus::non_finite), "non_finite");
}

TEST_P(QpSolverContract, RejectsSizesOtherThanTheSetupOnes) {
  auto solver = make({6, 3, 2});
  OcpQp qp = random_qp({7, 3, 2}, 4);
  OcpQpSolution solution(qp.dims);
  EXPECT_EQ(solver->solve(qp, solution).status, QpStatus::invalid_input);
  qp = random_qp({6, 3, 2}, 4);
  qp.B[2].resize(3, 1);
  EXPECT_EQ(solver->solve(qp, solution).status, QpStatus::invalid_input);
  auto unset = make_qp_solver(GetParam());
  EXPECT_EQ(unset->solve(qp, solution).status, QpStatus::invalid_input);
  EXPECT_THROW(make_qp_solver(GetParam())->setup({0, 3, 2}, {}), std::invalid_argument);
}

TEST_P(QpSolverContract, StopsAtTheIterationLimitWithAnHonestReport) {
  const OcpQp qp = nmpc_shaped_qp();
  QpSolverOptions options;
  options.max_iterations = 2;
  auto solver = make(qp.dims, options);
  OcpQpSolution solution(qp.dims);
  const QpSolveReport report = solver->solve(qp, solution);
  EXPECT_EQ(report.status, QpStatus::max_iterations);
  EXPECT_EQ(report.iterations, 2);
  EXPECT_GT(report.kkt_residual, kTolerance);
  EXPECT_DOUBLE_EQ(report.kkt_residual, kkt_residual(qp, solution));
}

TEST_P(QpSolverContract, WarmStartFromANeighbouringSolutionNeedsNoMoreIterations) {
  const OcpQp qp = nmpc_shaped_qp();
  OcpQpSolution previous(qp.dims);
  ASSERT_EQ(make(qp.dims)->solve(qp, previous).status, QpStatus::converged);
  // The next sample: the state moved a little, as it does between two 0.2 s feedbacks.
  OcpQp next = qp;
  next.initial_state[1] += 0.02;
  next.initial_state[2] -= 0.01;
  OcpQpSolution cold(qp.dims);
  const QpSolveReport cold_report = make(qp.dims)->solve(next, cold);
  QpSolverOptions warm_options;
  warm_options.warm_start = true;
  OcpQpSolution warm = previous;
  const QpSolveReport warm_report = make(qp.dims, warm_options)->solve(next, warm);
  ASSERT_EQ(cold_report.status, QpStatus::converged);
  ASSERT_EQ(warm_report.status, QpStatus::converged);
  EXPECT_LE(warm_report.iterations, cold_report.iterations);
  EXPECT_LE(max_primal_difference(cold, warm), 1e-6);
  RecordProperty("cold_iterations", cold_report.iterations);
  RecordProperty("warm_iterations", warm_report.iterations);
}

INSTANTIATE_TEST_SUITE_P(Backends, QpSolverContract, ::testing::Values("riccati_ipm", "sparse_ipm"),
                         [](const auto& info) { return std::string(info.param); });

TEST(QpSolverFactory, KnowsBothBackendsAndNothingElse) {
  EXPECT_EQ(make_qp_solver("riccati_ipm")->name(), "riccati_ipm");
  EXPECT_EQ(make_qp_solver("sparse_ipm")->name(), "sparse_ipm");
  EXPECT_EQ(make_qp_solver("qpOASES"), nullptr);
}

TEST(RiccatiIpm, PicksAFixedSizeKernelForTheShapesFurrowUsesOnly) {
  RiccatiIpmSolver solver;
  for (const OcpQpDimensions d : {OcpQpDimensions{15, 10, 3}, OcpQpDimensions{15, 10, 4},
                                  OcpQpDimensions{15, 11, 3}, OcpQpDimensions{15, 12, 4}}) {
    solver.setup(d, {});
    EXPECT_TRUE(solver.uses_fixed_size_kernel()) << d.nx << " x " << d.nu;
  }
  for (const OcpQpDimensions d :
       {OcpQpDimensions{15, 7, 3}, OcpQpDimensions{15, 12, 3}, OcpQpDimensions{15, 10, 0}}) {
    solver.setup(d, {});
    EXPECT_FALSE(solver.uses_fixed_size_kernel()) << d.nx << " x " << d.nu;
  }
}

}  // namespace
}  // namespace furrow::ocp
