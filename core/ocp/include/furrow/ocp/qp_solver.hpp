#pragma once
// One interface for every OCP QP backend, chosen in config by name.

#include <memory>
#include <string>
#include <string_view>

#include "furrow/ocp/ocp_qp.hpp"

namespace furrow::ocp {

enum class QpStatus : int {
  converged = 0,       ///< KKT residual below tolerance.
  max_iterations = 1,  ///< Iteration limit hit; solution may still be usable (see report).
  infeasible = 2,      ///< Bounds inconsistent (lower > upper) or no feasible point found.
  non_finite = 3,      ///< NaN or infinity appeared in data or iterates.
  numerical_error = 4, ///< Factorisation failed.
  invalid_input = 5,   ///< Dimensions differ from setup.
};

std::string_view qp_status_name(QpStatus status) noexcept;

struct QpSolverOptions {
  int max_iterations = 50;
  double tolerance = 1e-8;       ///< On the scaled KKT residual (stationarity, feasibility, mu).
  bool warm_start = false;       ///< Start from the solution passed in, where the method can.
};

struct QpSolveReport {
  QpStatus status = QpStatus::converged;
  int iterations = 0;
  double kkt_residual = 0.0;   ///< Max-norm of stationarity, primal residual, complementarity.
  double objective = 0.0;
  std::string_view message{};  ///< String literal.
  /// Usable by a controller: converged, or max_iterations with a finite, feasible iterate.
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

/// Max-norm KKT residual of `solution` for `qp` (stationarity, primal feasibility, bound
/// violation, complementarity): the yardstick every backend is tested against.
double kkt_residual(const OcpQp& qp, const OcpQpSolution& solution);

}  // namespace furrow::ocp
