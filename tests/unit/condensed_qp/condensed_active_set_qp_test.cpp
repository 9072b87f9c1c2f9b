// The dual active-set solver for condensed QPs: its solutions satisfy the KKT conditions, agree
// with riccati_ipm on condensed OCP QPs, warm starts reach the same optimum in fewer iterations,
// inconsistent constraints are reported as infeasible, the iteration limit is reported, setup
// rejects bad data, and solve() allocates nothing.

#include "furrow/ocp/condensed_active_set_qp.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>
#include <type_traits>
#include <vector>

#include "../qp/qp_test_problems.hpp"
#include "allocation_counter.hpp"

namespace furrow::ocp {
namespace {

static_assert(noexcept(std::declval<CondensedActiveSetQp&>().solve(
    std::declval<const Eigen::VectorXd&>(), std::declval<const Eigen::VectorXd&>(),
    std::declval<const Eigen::VectorXd&>(), ActiveSetStart::cold)));

struct DenseQp {
  Eigen::MatrixXd hessian;
  Eigen::VectorXd gradient;
  Eigen::MatrixXd constraints;
  Eigen::VectorXd lower;
  Eigen::VectorXd upper;
};

/// n variables, `general` random rows and a box on every variable; the bounds surround a known
/// feasible point, a third of them one-sided, and the gradient pulls well outside, so a good
/// share of rows is active at the optimum. H = L L' + I: eigenvalues >= 1.
DenseQp random_dense_qp(int n, int general, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  auto random_matrix = [&](int rows, int cols) { return testing::uniform_matrix(rng, rows, cols); };
  DenseQp qp;
  const Eigen::MatrixXd l = 0.5 * random_matrix(n, n);
  qp.hessian = l * l.transpose() + Eigen::MatrixXd::Identity(n, n);
  qp.gradient = 5.0 * random_matrix(n, 1);
  qp.constraints.resize(general + n, n);
  qp.constraints.topRows(general) = random_matrix(general, n);
  qp.constraints.bottomRows(n).setIdentity();
  const Eigen::VectorXd feasible = 0.3 * random_matrix(n, 1);
  const Eigen::VectorXd centre = qp.constraints * feasible;
  const int m = general + n;
  qp.lower.resize(m);
  qp.upper.resize(m);
  for (int i = 0; i < m; ++i) {
    qp.lower(i) = centre(i) - 0.2 - 0.8 * std::abs(uni(rng));
    qp.upper(i) = centre(i) + 0.2 + 0.8 * std::abs(uni(rng));
    const double pick = uni(rng);
    if (pick < -0.66) qp.lower(i) = -kInfinity;
    if (pick > 0.66) qp.upper(i) = kInfinity;
  }
  return qp;
}

struct KktErrors {
  double stationarity = 0.0;
  double primal = 0.0;
  double wrong_sign = 0.0;       ///< |y_i| on a side the row is not at, or y of a free row.
  double complementarity = 0.0;  ///< |y_i| * distance to the bound its sign names.
};

/// The KKT conditions of min 0.5 x'Hx + g'x s.t. l <= Cx <= u, computed here from scratch.
KktErrors kkt_errors(const DenseQp& qp, const Eigen::VectorXd& x, const Eigen::VectorXd& y) {
  KktErrors e;
  e.stationarity =
      (qp.hessian * x + qp.gradient + qp.constraints.transpose() * y).cwiseAbs().maxCoeff();
  const Eigen::VectorXd cx = qp.constraints * x;
  for (int i = 0; i < cx.size(); ++i) {
    e.primal = std::max({e.primal, qp.lower(i) - cx(i), cx(i) - qp.upper(i)});
    if (y(i) > 0.0) {
      if (std::isinf(qp.upper(i)))
        e.wrong_sign = std::max(e.wrong_sign, y(i));
      else
        e.complementarity = std::max(e.complementarity, y(i) * std::abs(qp.upper(i) - cx(i)));
    } else if (y(i) < 0.0) {
      if (std::isinf(qp.lower(i)))
        e.wrong_sign = std::max(e.wrong_sign, -y(i));
      else
        e.complementarity = std::max(e.complementarity, -y(i) * std::abs(cx(i) - qp.lower(i)));
    }
  }
  return e;
}

CondensedActiveSetQp solver_for(const DenseQp& qp, CondensedActiveSetOptions options = {}) {
  CondensedActiveSetQp solver;
  solver.setup(qp.hessian, qp.constraints, options);
  return solver;
}

// The data are O(1), H's eigenvalues lie in [1, ~15] and the solver stops at 1e-9 on its own
// residual; rounding in the precomputed H^{-1} and G adds ~1e-13. 1e-8 leaves room for
// n = 30 and still catches any wrong active set (those miss by >= 1e-3).
constexpr double kKktTolerance = 1e-8;

TEST(CondensedActiveSetQp, SolutionsOfRandomQpsSatisfyTheKktConditions) {
  int total_active = 0;
  for (unsigned seed = 1; seed <= 40; ++seed) {
    SCOPED_TRACE(seed);
    const DenseQp qp = random_dense_qp(20 + static_cast<int>(seed % 11), 30, seed);
    CondensedActiveSetQp solver = solver_for(qp);
    const QpSolveReport report =
        solver.solve(qp.gradient, qp.lower, qp.upper, ActiveSetStart::cold);
    ASSERT_EQ(report.status, QpStatus::converged) << report.message;
    EXPECT_TRUE(report.solution_usable);
    EXPECT_LE(report.kkt_residual, 1e-9);
    const KktErrors e = kkt_errors(qp, solver.solution(), solver.multipliers());
    EXPECT_LE(e.stationarity, kKktTolerance);
    EXPECT_LE(e.primal, kKktTolerance);
    EXPECT_EQ(e.wrong_sign, 0.0);
    EXPECT_LE(e.complementarity, kKktTolerance);
    // Multipliers are nonzero exactly on the reported active set.
    int nonzero = 0;
    for (int i = 0; i < solver.multipliers().size(); ++i) nonzero += solver.multipliers()(i) != 0;
    EXPECT_LE(nonzero, static_cast<int>(solver.active_set().size()));
    const double objective = 0.5 * solver.solution().dot(qp.hessian * solver.solution()) +
                             qp.gradient.dot(solver.solution());
    EXPECT_NEAR(report.objective, objective, 1e-10 * (1.0 + std::abs(objective)));
    total_active += static_cast<int>(solver.active_set().size());
  }
  // Not a trivial set of problems: on average several constraints bind.
  EXPECT_GT(total_active, 40 * 4);
  std::printf("active constraints over 40 problems: %d\n", total_active);
}

/// The OCP QP condensed on its inputs, x_k = Phi_k x_0 + sum_j Gamma_kj u_j + beta_k: the
/// variables are the stacked inputs, the rows the finite state bounds at k = 1..N and the
/// input bounds. `row_of` names each row: (stage, index, is_state).
struct CondensedOcp {
  DenseQp qp;
  struct Row {
    int stage;
    int index;
    bool state;
  };
  std::vector<Row> rows;
};

CondensedOcp condense(const OcpQp& ocp) {
  const int n = ocp.dims.horizon, nx = ocp.dims.nx, nu = ocp.dims.nu;
  const int sx = nx * (n + 1), su = nu * n;
  Eigen::MatrixXd gamma = Eigen::MatrixXd::Zero(sx, su);
  Eigen::VectorXd offset(sx);
  offset.head(nx) = ocp.initial_state;
  for (int k = 0; k < n; ++k) {
    gamma.middleRows((k + 1) * nx, nx) = ocp.A[k] * gamma.middleRows(k * nx, nx);
    gamma.block((k + 1) * nx, k * nu, nx, nu) = ocp.B[k];
    offset.segment((k + 1) * nx, nx) = ocp.A[k] * offset.segment(k * nx, nx) + ocp.b[k];
  }
  Eigen::MatrixXd q = Eigen::MatrixXd::Zero(sx, sx), s = Eigen::MatrixXd::Zero(su, sx);
  Eigen::MatrixXd r = Eigen::MatrixXd::Zero(su, su);
  Eigen::VectorXd qv(sx), rv(su);
  for (int k = 0; k <= n; ++k) {
    q.block(k * nx, k * nx, nx, nx) = ocp.Q[k];
    qv.segment(k * nx, nx) = ocp.q[k];
    if (k == n) break;
    s.block(k * nu, k * nx, nu, nx) = ocp.S[k];
    r.block(k * nu, k * nu, nu, nu) = ocp.R[k];
    rv.segment(k * nu, nu) = ocp.r[k];
  }
  CondensedOcp c;
  const Eigen::MatrixXd sg = s * gamma;
  c.qp.hessian = gamma.transpose() * q * gamma + sg + sg.transpose() + r;
  c.qp.hessian = 0.5 * (c.qp.hessian + c.qp.hessian.transpose()).eval();
  c.qp.gradient = gamma.transpose() * (q * offset + qv) + s * offset + rv;
  std::vector<Eigen::RowVectorXd> rows;
  std::vector<double> lower, upper;
  for (int k = 1; k <= n; ++k) {
    for (int i = 0; i < nx; ++i) {
      if (std::isinf(ocp.x_lower[k](i)) && std::isinf(ocp.x_upper[k](i))) continue;
      rows.push_back(gamma.row(k * nx + i));
      lower.push_back(ocp.x_lower[k](i) - offset(k * nx + i));
      upper.push_back(ocp.x_upper[k](i) - offset(k * nx + i));
      c.rows.push_back({k, i, true});
    }
  }
  for (int k = 0; k < n; ++k) {
    for (int i = 0; i < nu; ++i) {
      if (std::isinf(ocp.u_lower[k](i)) && std::isinf(ocp.u_upper[k](i))) continue;
      Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(su);
      row(k * nu + i) = 1.0;
      rows.push_back(row);
      lower.push_back(ocp.u_lower[k](i));
      upper.push_back(ocp.u_upper[k](i));
      c.rows.push_back({k, i, false});
    }
  }
  c.qp.constraints.resize(static_cast<int>(rows.size()), su);
  c.qp.lower.resize(static_cast<int>(rows.size()));
  c.qp.upper.resize(static_cast<int>(rows.size()));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    c.qp.constraints.row(static_cast<int>(i)) = rows[i];
    c.qp.lower(static_cast<int>(i)) = lower[i];
    c.qp.upper(static_cast<int>(i)) = upper[i];
  }
  return c;
}

TEST(CondensedActiveSetQp, AgreesWithRiccatiIpmOnCondensedOcpQps) {
  for (unsigned seed = 1; seed <= 10; ++seed) {
    SCOPED_TRACE(seed);
    const OcpQp ocp = testing::random_qp({8, 4, 2}, seed);
    const CondensedOcp condensed = condense(ocp);
    CondensedActiveSetQp solver = solver_for(condensed.qp);
    const QpSolveReport report = solver.solve(condensed.qp.gradient, condensed.qp.lower,
                                              condensed.qp.upper, ActiveSetStart::cold);
    ASSERT_EQ(report.status, QpStatus::converged) << report.message;

    auto ipm = make_qp_solver("riccati_ipm");
    QpSolverOptions options;
    options.tolerance = 1e-10;
    ipm->setup(ocp.dims, options);
    OcpQpSolution reference(ocp.dims);
    ASSERT_EQ(ipm->solve(ocp, reference).status, QpStatus::converged);

    // riccati_ipm stops at a 1e-10 KKT residual; with stage Hessians >= 0.05 I its inputs and
    // multipliers are within ~1e-8 of the optimum. 1e-6 is the bound the backends agree to.
    double input_difference = 0.0;
    for (int k = 0; k < ocp.dims.horizon; ++k) {
      input_difference =
          std::max(input_difference,
                   (solver.solution().segment(2 * k, 2) - reference.u[k]).cwiseAbs().maxCoeff());
    }
    EXPECT_LE(input_difference, 1e-6);
    double multiplier_difference = 0.0;
    int active = 0;
    for (std::size_t i = 0; i < condensed.rows.size(); ++i) {
      const CondensedOcp::Row& row = condensed.rows[i];
      const double ipm_multiplier = row.state ? reference.lam_x_upper[row.stage](row.index) -
                                                    reference.lam_x_lower[row.stage](row.index)
                                              : reference.lam_u_upper[row.stage](row.index) -
                                                    reference.lam_u_lower[row.stage](row.index);
      const double ours = solver.multipliers()(static_cast<int>(i));
      multiplier_difference = std::max(multiplier_difference, std::abs(ours - ipm_multiplier));
      active += ours != 0.0;
    }
    EXPECT_LE(multiplier_difference, 1e-6);
    EXPECT_GT(active, 0);  // The bounds of random_qp are tight enough that some bind.
  }
}

TEST(CondensedActiveSetQp, WarmStartFromTheActiveSetReachesTheSameOptimumInFewerIterations) {
  int cold_iterations = 0, warm_iterations = 0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    SCOPED_TRACE(seed);
    DenseQp qp = random_dense_qp(24, 30, 100 + seed);
    CondensedActiveSetQp solver = solver_for(qp);
    ASSERT_EQ(solver.solve(qp.gradient, qp.lower, qp.upper, ActiveSetStart::cold).status,
              QpStatus::converged);
    const std::vector<ActiveBound> previous(solver.active_set().begin(), solver.active_set().end());
    // The next "tick": the gradient moves by 2 %.
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> uni(-1.0, 1.0);
    for (int i = 0; i < qp.gradient.size(); ++i) qp.gradient(i) *= 1.0 + 0.02 * uni(rng);

    const QpSolveReport cold = solver.solve(qp.gradient, qp.lower, qp.upper, ActiveSetStart::cold);
    ASSERT_EQ(cold.status, QpStatus::converged);
    const Eigen::VectorXd cold_solution = solver.solution();
    ASSERT_TRUE(solver.set_working_set(previous));
    const QpSolveReport warm =
        solver.solve(qp.gradient, qp.lower, qp.upper, ActiveSetStart::working_set);
    ASSERT_EQ(warm.status, QpStatus::converged);
    // Both are the unique optimum to the solvers' tolerance (strictly convex, 1e-9 residual).
    EXPECT_LE((solver.solution() - cold_solution).cwiseAbs().maxCoeff(), 1e-8);
    EXPECT_LE(warm.iterations, cold.iterations);
    cold_iterations += cold.iterations;
    warm_iterations += warm.iterations;
    // Warm from its own optimum: nothing to add or drop.
    const QpSolveReport again =
        solver.solve(qp.gradient, qp.lower, qp.upper, ActiveSetStart::working_set);
    EXPECT_EQ(again.iterations, 0);
  }
  std::printf("iterations over 20 perturbed problems: cold %d, warm %d\n", cold_iterations,
              warm_iterations);
  EXPECT_LT(warm_iterations, cold_iterations / 3);
}

TEST(CondensedActiveSetQp, AWrongWorkingSetIsRepairedToTheSameOptimum) {
  const DenseQp qp = random_dense_qp(20, 30, 7);
  CondensedActiveSetQp solver = solver_for(qp);
  ASSERT_EQ(solver.solve(qp.gradient, qp.lower, qp.upper, ActiveSetStart::cold).status,
            QpStatus::converged);
  const Eigen::VectorXd optimum = solver.solution();
  // Every finite bound of the first 20 rows, whether active or not, on the side it has.
  std::vector<ActiveBound> wrong;
  for (int i = 0; i < 20; ++i) {
    wrong.push_back({i, std::isfinite(qp.lower(i)) ? BoundSide::lower : BoundSide::upper});
  }
  ASSERT_TRUE(solver.set_working_set(wrong));
  const QpSolveReport report =
      solver.solve(qp.gradient, qp.lower, qp.upper, ActiveSetStart::working_set);
  ASSERT_EQ(report.status, QpStatus::converged) << report.message;
  EXPECT_LE((solver.solution() - optimum).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_GT(report.iterations, 0);
}

TEST(CondensedActiveSetQp, SetWorkingSetRejectsRowsOutOfRangeAndDuplicates) {
  const DenseQp qp = random_dense_qp(5, 4, 3);
  CondensedActiveSetQp solver = solver_for(qp);
  const std::vector<ActiveBound> out_of_range{{9, BoundSide::upper}};
  EXPECT_FALSE(solver.set_working_set(out_of_range));
  const std::vector<ActiveBound> twice{{1, BoundSide::upper}, {1, BoundSide::lower}};
  EXPECT_FALSE(solver.set_working_set(twice));
  EXPECT_TRUE(solver.working_set().empty());
  const std::vector<ActiveBound> good{{1, BoundSide::upper}, {2, BoundSide::lower}};
  EXPECT_TRUE(solver.set_working_set(good));
  EXPECT_EQ(solver.working_set().size(), 2u);
}

TEST(CondensedActiveSetQp, LinearlyDependentActiveRowsStillGiveTheOptimum) {
  // x1 <= 1 three times over (x1, 2 x1, x1 + 0 x2) and x1 + x2 <= 1.5; the gradient pulls to
  // (5, 1). Optimum (1, 0.5), multipliers 3.5 on x1 <= 1 (however it is shared among the three
  // copies) and 0.5 on the sum: at most two of the rows can be active at once.
  DenseQp qp;
  qp.hessian = Eigen::Matrix2d::Identity();
  qp.gradient = Eigen::Vector2d(-5.0, -1.0);
  qp.constraints.resize(4, 2);
  qp.constraints << 1, 0, 2, 0, 1, 0, 1, 1;
  qp.lower = Eigen::Vector4d::Constant(-kInfinity);
  qp.upper = Eigen::Vector4d(1.0, 2.0, 1.0, 1.5);
  CondensedActiveSetQp solver = solver_for(qp);
  const QpSolveReport report = solver.solve(qp.gradient, qp.lower, qp.upper, ActiveSetStart::cold);
  ASSERT_EQ(report.status, QpStatus::converged) << report.message;
  EXPECT_NEAR(solver.solution()(0), 1.0, 1e-12);
  EXPECT_NEAR(solver.solution()(1), 0.5, 1e-12);
  EXPECT_LE(solver.active_set().size(), 2u);
  const Eigen::VectorXd& y = solver.multipliers();
  EXPECT_NEAR(y(0) + 2.0 * y(1) + y(2), 3.5, 1e-12);
  EXPECT_NEAR(y(3), 0.5, 1e-12);
  const KktErrors e = kkt_errors(qp, solver.solution(), solver.multipliers());
  EXPECT_LE(e.stationarity, 1e-12);
  EXPECT_EQ(e.wrong_sign, 0.0);
}

TEST(CondensedActiveSetQp, InconsistentConstraintsAreReportedInfeasible) {
  // x1 + x2 >= 2 with x1 <= 0.5 and x2 <= 0.5: each pair is feasible, all three are not.
  DenseQp qp;
  qp.hessian = Eigen::Matrix2d::Identity();
  qp.gradient = Eigen::Vector2d(-1.0, 0.3);
  qp.constraints.resize(3, 2);
  qp.constraints << 1, 1, 1, 0, 0, 1;
  qp.lower = Eigen::Vector3d(2.0, -kInfinity, -kInfinity);
  qp.upper = Eigen::Vector3d(kInfinity, 0.5, 0.5);
  CondensedActiveSetQp solver = solver_for(qp);
  const QpSolveReport report = solver.solve(qp.gradient, qp.lower, qp.upper, ActiveSetStart::cold);
  EXPECT_EQ(report.status, QpStatus::infeasible);
  EXPECT_FALSE(report.solution_usable);
  EXPECT_EQ(report.message,
            "a violated row is a combination of active rows: the constraints are inconsistent");
  EXPECT_TRUE(solver.working_set().empty());

  // Crossed bounds are caught before iterating.
  qp.lower(1) = 0.6;
  const QpSolveReport crossed = solver.solve(qp.gradient, qp.lower, qp.upper, ActiveSetStart::cold);
  EXPECT_EQ(crossed.status, QpStatus::infeasible);
  EXPECT_EQ(crossed.message, "a row's lower bound exceeds its upper bound, or is +infinity");
}

TEST(CondensedActiveSetQp, ReportsTheIterationLimit) {
  const DenseQp qp = random_dense_qp(20, 30, 11);
  CondensedActiveSetQp unlimited = solver_for(qp);
  const QpSolveReport full = unlimited.solve(qp.gradient, qp.lower, qp.upper, ActiveSetStart::cold);
  ASSERT_EQ(full.status, QpStatus::converged);
  ASSERT_GE(full.iterations, 3);
  CondensedActiveSetOptions options;
  options.max_iterations = 2;
  CondensedActiveSetQp limited = solver_for(qp, options);
  const QpSolveReport report = limited.solve(qp.gradient, qp.lower, qp.upper, ActiveSetStart::cold);
  EXPECT_EQ(report.status, QpStatus::max_iterations);
  EXPECT_EQ(report.iterations, 2);
  EXPECT_FALSE(report.solution_usable);
  EXPECT_GT(report.kkt_residual, 1e-3);  // A constraint is still violated.
}

TEST(CondensedActiveSetQp, RejectsBadSolveInputWithATypedStatus) {
  const DenseQp qp = random_dense_qp(6, 4, 5);
  CondensedActiveSetQp solver = solver_for(qp);
  const Eigen::VectorXd short_gradient = Eigen::VectorXd::Zero(5);
  EXPECT_EQ(solver.solve(short_gradient, qp.lower, qp.upper, ActiveSetStart::cold).status,
            QpStatus::invalid_input);
  Eigen::VectorXd nan_gradient = qp.gradient;
  nan_gradient(2) = std::nan("");
  EXPECT_EQ(solver.solve(nan_gradient, qp.lower, qp.upper, ActiveSetStart::cold).status,
            QpStatus::non_finite);
  CondensedActiveSetQp unset;
  EXPECT_EQ(unset.solve(qp.gradient, qp.lower, qp.upper, ActiveSetStart::cold).status,
            QpStatus::invalid_input);
}

TEST(CondensedActiveSetQp, SetupRejectsAnIndefiniteHessianAndMismatchedSizes) {
  CondensedActiveSetQp solver;
  const Eigen::Matrix2d indefinite{{1.0, 0.0}, {0.0, -1.0}};
  try {
    solver.setup(indefinite, Eigen::MatrixXd::Zero(0, 2), {});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& error) {
    EXPECT_STREQ(error.what(), "hessian is not positive definite (Cholesky failed)");
  }
  try {
    solver.setup(Eigen::Matrix2d::Identity(), Eigen::MatrixXd::Zero(3, 4), {});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& error) {
    EXPECT_STREQ(error.what(), "constraints must have 2 columns (the hessian's size), got 3 x 4");
  }
}

TEST(CondensedActiveSetQp, SolveAllocatesNothing) {
  const DenseQp qp = random_dense_qp(30, 40, 21);
  CondensedActiveSetQp solver = solver_for(qp);
  const Eigen::VectorXd next_gradient = 1.01 * qp.gradient;
  QpSolveReport cold, warm;
  const long allocations = furrow::testing::allocations_during([&] {
    cold = solver.solve(qp.gradient, qp.lower, qp.upper, ActiveSetStart::cold);
    warm = solver.solve(next_gradient, qp.lower, qp.upper, ActiveSetStart::working_set);
  });
  EXPECT_EQ(cold.status, QpStatus::converged);
  EXPECT_EQ(warm.status, QpStatus::converged);
  EXPECT_GT(solver.active_set().size(), 0u);
  EXPECT_EQ(allocations, 0);
}

// Negative control: the counter this file relies on sees a dynamic Eigen temporary, the
// regression a tick path is most likely to bring, so the tests above can fail.
TEST(CondensedActiveSetQpNegativeControl, TheCounterSeesAnEigenTemporary) {
  EXPECT_GT(::furrow::testing::allocations_of_an_eigen_temporary(), 0);
}

}  // namespace
}  // namespace furrow::ocp
