#pragma once
// "riccati_ipm": primal-dual interior point (Mehrotra predictor-corrector) for the box-constrained
// OCP QP; every Newton system is solved by a backward Riccati recursion and a forward rollout in
// O(N (nx + nu)^3). All memory is sized in setup(); solve() allocates nothing.

#include <memory>

#include "furrow/ocp/qp_solver.hpp"

namespace furrow::ocp {

class RiccatiIpmSolver final : public OcpQpSolver {
 public:
  RiccatiIpmSolver();
  ~RiccatiIpmSolver() override;

  std::string_view name() const noexcept override { return "riccati_ipm"; }
  /// Throws std::invalid_argument for horizon < 1, nx < 1, nu < 0, max_iterations < 1,
  /// tolerance <= 0 or regularization < 0.
  void setup(const OcpQpDimensions& dimensions, const QpSolverOptions& options) override;
  QpSolveReport solve(const OcpQp& qp, OcpQpSolution& solution) noexcept override;

  /// True when setup() chose a kernel compiled for fixed sizes: (nx, nu) = (10, 3) the NMPC QP,
  /// (10, 4) and (11, 3) the NMHE QP (drawbar angle per interval or window-constant), (12, 4) the
  /// LMPC QP. Every other shape runs the general Eigen::Dynamic kernel.
  bool uses_fixed_size_kernel() const noexcept;

  class Kernel;

 private:
  std::unique_ptr<Kernel> kernel_;
};

}  // namespace furrow::ocp
