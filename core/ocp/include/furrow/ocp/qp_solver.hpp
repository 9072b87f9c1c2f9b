#pragma once
// One interface for every OCP QP backend, chosen in config by name.

#include <memory>
#include <string>
#include <string_view>

#include "furrow/ocp/ocp_qp.hpp"

namespace furrow::ocp {

enum class QpStatus : int {
  converged = 0,        ///< KKT residual below tolerance.
  max_iterations = 1,   ///< Iteration limit hit; solution may still be usable (see report).
  infeasible = 2,       ///< Bounds inconsistent (lower > upper) or no feasible point found.
  non_finite = 3,       ///< NaN or infinity appeared in data or iterates.
  numerical_error = 4,  ///< Factorisation failed.
  invalid_input = 5,    ///< Dimensions differ from setup.
  /// QpSolverOptions::max_time_us spent first; solution may still be usable (see report).
  max_time_reached = 6,
};

std::string_view qp_status_name(QpStatus status) noexcept;

struct QpSolverOptions {
  int max_iterations = 50;
  double tolerance = 1e-8;  ///< On kkt_residual() of the returned solution (absolute max-norm).
  bool warm_start = false;  ///< Start from the solution passed in, where the method can.
  /// Static regularisation added to the Newton systems' Hessian diagonal (and, negated, to the dual
  /// block of sparse_ipm's KKT matrix) so that PSD Q with zero rows stays factorisable. The
  /// iterates are corrected against the unregularised residuals, so the solution is unaffected.
  double regularization = 1e-10;
  /// Wall-time budget of one solve in microseconds (0: none), like acados' timeout: once the
  /// iterate is usable (dynamics and bounds met, QpSolveReport::solution_usable), no new
  /// iteration starts that would, at the pace of the ones before, end past it; the iterate is
  /// then returned with max_time_reached. Before it is usable the solve goes on regardless.
  double max_time_us = 0.0;
};

struct QpSolveReport {
  QpStatus status = QpStatus::converged;
  int iterations = 0;
  double kkt_residual = 0.0;  ///< Max-norm of stationarity, primal residual, complementarity.
  /// qp_objective() of the returned solution; RtiSolver builds the NLP cost from it.
  double objective = 0.0;
  std::string_view message{};  ///< String literal.
  /// Usable by a controller: converged, or max_iterations / max_time_reached with a finite,
  /// feasible iterate.
  bool solution_usable = false;
};

class OcpQpSolver {
 public:
  virtual ~OcpQpSolver() = default;
  virtual std::string_view name() const noexcept = 0;
  /// Sizes all memory for `dimensions`; after this, solve() allocates nothing.
  virtual void setup(const OcpQpDimensions& dimensions, const QpSolverOptions& options) = 0;
  /// Solves `qp` into `solution` (which must have the setup dimensions). With warm_start,
  /// `solution` holds the starting guess on entry. Never throws.
  virtual QpSolveReport solve(const OcpQp& qp, OcpQpSolution& solution) noexcept = 0;
};

/// "riccati_ipm" (structure-exploiting, ours), "sparse_ipm" (KKT factorised by CHOLMOD).
/// Returns null for an unknown name.
std::unique_ptr<OcpQpSolver> make_qp_solver(std::string_view name);

/// The parts of the KKT residual, each a max-norm over all stages.
struct KktResiduals {
  double stationarity = 0.0;  ///< Gradient of the Lagrangian w.r.t. x_k, u_k.
  double dynamics = 0.0;      ///< A x + B u + b - x_next.
  double bounds = 0.0;        ///< Bound violation max(0, lower - z, z - upper).
  double complementarity =
      0.0;                 ///< |lam * (z - bound)| for finite bounds; |lam| for infinite ones.
  double dual_sign = 0.0;  ///< max(0, -lam): violation of lam >= 0.
  double max() const noexcept;
};

/// Max-norm KKT residual of `solution` for `qp` (stationarity, primal feasibility, bound
/// violation, complementarity): the yardstick every backend is tested against. Unscaled; returns
/// +infinity for mismatched sizes and NaN if the data or solution hold NaN. Allocates nothing.
double kkt_residual(const OcpQp& qp, const OcpQpSolution& solution) noexcept;
KktResiduals kkt_residuals(const OcpQp& qp, const OcpQpSolution& solution) noexcept;

/// The checks every backend makes before iterating: sizes (invalid_input), NaN or infinite data
/// other than infinite bounds (non_finite), lower > upper or bounds of +-infinity on the wrong
/// side (infeasible). Returns converged with an empty message when `qp` is well-formed.
struct QpDataCheck {
  QpStatus status = QpStatus::converged;
  std::string_view message{};  ///< String literal.
  bool ok() const noexcept { return status == QpStatus::converged; }
};
QpDataCheck check_qp_data(const OcpQp& qp, const OcpQpDimensions& dimensions) noexcept;

/// Throws std::invalid_argument naming the field when horizon < 1, nx < 1, nu < 0,
/// max_iterations < 1, tolerance <= 0, regularization < 0 or max_time_us < 0 (non-finite values
/// included).
void require_valid_setup(const OcpQpDimensions& dimensions, const QpSolverOptions& options);

}  // namespace furrow::ocp
