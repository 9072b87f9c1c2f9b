#pragma once
// A dual active-set solver (Goldfarb-Idnani) for dense QPs whose Hessian and constraint matrix
// are fixed at setup, as a condensed linear MPC's are:
//
//   min 0.5 x'H x + g'x   s.t.   lower <= C x <= upper      (entries may be +-infinity)
//
// H (n x n) is symmetric positive definite, C is m x n; only g, lower and upper change per solve.
// Setup factors H once and precomputes M = H^{-1} C' and the dual Hessian G = C H^{-1} C'. A solve
// starts at the unconstrained minimiser x0 = -H^{-1} g, or at the optimum of a given working set,
// and repeatedly adds the most violated constraint, dropping active ones whose multiplier would
// turn negative on the way. The iterate stays dual feasible, so the first primal-feasible one is
// the optimum. Each step works only on the rows of G of the active constraints, through a
// Cholesky factor of G_WW (one new row on an add, a rank-one update on a drop): O(m q) per step
// for q active constraints, instead of O(n^2) for a primal factor update.
//
// Setup validates and allocates; solve() is noexcept and allocates nothing.

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

#include "furrow/ocp/qp_solver.hpp"

namespace furrow::ocp {

/// Which of a row's two bounds holds with equality. The value is the sign of the row's signed
/// multiplier: C x = upper with multiplier >= 0, C x = lower with multiplier <= 0.
enum class BoundSide : std::int8_t { lower = -1, upper = 1 };

struct ActiveBound {
  int row = 0;
  BoundSide side = BoundSide::upper;
  bool operator==(const ActiveBound&) const = default;
};

enum class ActiveSetStart {
  cold,         ///< From the unconstrained minimiser.
  working_set,  ///< From the optimum of the working set (the last solve's active set, or one set).
};

struct CondensedActiveSetOptions {
  int max_iterations = 100;  ///< Adds plus drops per solve.
  /// A solve stops when no constraint is violated by more than this; converged also requires the
  /// measured KKT residual (max-norm, as kkt_residual() of the OCP QP) to be below it.
  double tolerance = 1e-9;
  /// A candidate row counts as a linear combination of the active rows when its Schur complement
  /// G_pp - G_pW G_WW^{-1} G_Wp is below this times G_pp.
  double dependence_tolerance = 1e-12;
};

class CondensedActiveSetQp {
 public:
  /// Validates and allocates for `hessian` (n x n, n >= 1, finite, symmetric to 1e-12 relative,
  /// positive definite) and `constraints` (m x n, m >= 0, finite). Throws std::invalid_argument
  /// naming the violated condition.
  void setup(const Eigen::MatrixXd& hessian, const Eigen::MatrixXd& constraints,
             const CondensedActiveSetOptions& options);

  int variables() const noexcept { return variables_; }
  int constraints() const noexcept { return constraints_count_; }
  const CondensedActiveSetOptions& options() const noexcept { return options_; }

  /// Solves for `gradient` (n) and the row bounds `lower`, `upper` (m). Statuses: converged;
  /// max_iterations (not usable: a dual method's iterate violates a constraint until the end);
  /// infeasible (lower > upper, a bound of +infinity below or -infinity above, or a violated
  /// row that is a combination of active rows with no multiplier left to release);
  /// non_finite (NaN in the data); numerical_error (no row violated but the KKT residual above
  /// tolerance); invalid_input (sizes differ from setup, or no setup).
  QpSolveReport solve(const Eigen::VectorXd& gradient, const Eigen::VectorXd& lower,
                      const Eigen::VectorXd& upper, ActiveSetStart start) noexcept;

  /// Replaces the working set the next `working_set` start begins from. Returns false (and
  /// leaves it empty) for a row out of range, a row listed twice, or more entries than
  /// min(variables, constraints). Bounds that are infinite or linearly dependent at solve time
  /// are skipped then.
  bool set_working_set(std::span<const ActiveBound> bounds) noexcept;
  void clear_working_set() noexcept { working_count_ = 0; }
  std::span<const ActiveBound> working_set() const noexcept {
    return {working_.data(), static_cast<std::size_t>(working_count_)};
  }

  /// Results of the last solve (valid after converged; the last iterate otherwise).
  const Eigen::VectorXd& solution() const noexcept { return solution_; }
  /// Signed multiplier per row: > 0 at its upper bound, < 0 at its lower bound, 0 inactive. The
  /// Lagrangian is 0.5 x'Hx + g'x + multipliers'(C x - active bound).
  const Eigen::VectorXd& multipliers() const noexcept { return multipliers_; }
  /// C x of solution().
  const Eigen::VectorXd& constraint_values() const noexcept { return constraint_values_; }
  /// The active constraints at solution(), in the order they were added.
  std::span<const ActiveBound> active_set() const noexcept {
    return {active_.data(), static_cast<std::size_t>(active_count_)};
  }

 private:
  bool append_active(int row, BoundSide side, double signed_multiplier) noexcept;
  void remove_active(int position) noexcept;
  void solve_active_schur(const double* rhs, double* out) const noexcept;
  void project_candidate(int row) noexcept;
  double bound_of(int row, BoundSide side) const noexcept;
  QpSolveReport finish(const Eigen::VectorXd& gradient, const Eigen::VectorXd& lower,
                       const Eigen::VectorXd& upper, QpSolveReport report) noexcept;

  CondensedActiveSetOptions options_;
  bool ready_ = false;
  int variables_ = 0;
  int constraints_count_ = 0;
  Eigen::MatrixXd unconstrained_map_;       ///< [-H^{-1}; -C H^{-1}]: g -> (x0, C x0).
  Eigen::MatrixXd residual_map_;            ///< [H; C]: x -> (H x, C x).
  Eigen::MatrixXd constraints_transposed_;  ///< C', so a row of C is a contiguous column.
  Eigen::MatrixXd primal_map_;              ///< M = H^{-1} C', n x m.
  Eigen::MatrixXd dual_hessian_;            ///< G = C H^{-1} C', m x m.
  Eigen::VectorXd inverse_row_norm_;        ///< 1 / sqrt(G_ii), 0 for a zero row.

  // Per-solve memory, sized at setup.
  const double* lower_ = nullptr;  ///< The bounds of the solve in progress.
  const double* upper_ = nullptr;
  Eigen::VectorXd unconstrained_;     ///< (x0, C x0), x0 = -H^{-1} g.
  Eigen::VectorXd products_;          ///< (H x, C x) of the solution.
  Eigen::VectorXd rows_;              ///< C x of the current iterate: C x0 - G_:W u_W.
  Eigen::MatrixXd schur_factor_;      ///< Lower Cholesky factor of G_WW, max_active square.
  Eigen::VectorXd inverse_diagonal_;  ///< 1 / L_ii.
  Eigen::VectorXd schur_column_;      ///< G_Wp of the candidate.
  Eigen::VectorXd forward_;           ///< L^{-1} G_Wp.
  Eigen::VectorXd direction_;         ///< G_WW^{-1} G_Wp.
  Eigen::VectorXd work_;
  double candidate_schur_ = 0.0;  ///< G_pp - |L^{-1} G_Wp|^2.
  std::vector<ActiveBound> active_;
  std::vector<double> active_multipliers_;  ///< Signed, per active position.
  std::vector<std::int8_t> row_side_;       ///< 0 inactive, else the active BoundSide.
  int active_count_ = 0;
  std::vector<ActiveBound> working_;
  int working_count_ = 0;
  Eigen::VectorXd solution_;
  Eigen::VectorXd multipliers_;
  Eigen::VectorXd constraint_values_;
  Eigen::VectorXd stationarity_;
};

}  // namespace furrow::ocp
