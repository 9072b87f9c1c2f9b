#pragma once
// "sparse_ipm": a general sparse primal-dual interior point (Mehrotra predictor-corrector) on the
// same QP, the stages stacked into one vector. Each Newton system is the full quasi-definite KKT
// matrix [H + D + rho I, C'; C, -delta I], factorised by CHOLMOD's simplicial LDL' (through
// Eigen's CholmodSupport) and polished by iterative refinement against the unregularised matrix.
// The pattern is fixed, so the symbolic analysis (fill-reducing ordering) runs once in setup().
// The independent cross-check of riccati_ipm, and the backend whose cost grows gently in N.

#include <memory>

#include "furrow/ocp/qp_solver.hpp"

namespace furrow::ocp {

class SparseIpmSolver final : public OcpQpSolver {
 public:
  SparseIpmSolver();
  ~SparseIpmSolver() override;

  std::string_view name() const noexcept override { return "sparse_ipm"; }
  /// Throws std::invalid_argument as require_valid_setup(). The x_0-fixed and x_0-free problems
  /// have different KKT patterns: setup analyses both, so initial_state_fixed may change per solve.
  void setup(const OcpQpDimensions& dimensions, const QpSolverOptions& options) override;
  QpSolveReport solve(const OcpQp& qp, OcpQpSolution& solution) noexcept override;

  /// Size of the KKT matrix factorised for the x_0-fixed problem, and its stored nonzeros (lower
  /// triangle) and those of its factor: for documentation and tests.
  struct KktStatistics {
    long dimension = 0;
    long matrix_nonzeros = 0;
    long factor_nonzeros = 0;
  };
  KktStatistics kkt_statistics() const noexcept;

  class Impl;

 private:
  OcpQpDimensions dims_{};
  std::unique_ptr<Impl> impl_[2];  // [0]: x_0 fixed, [1]: x_0 free.
};

}  // namespace furrow::ocp
