#pragma once
// Solves a ShootingOcp as one NLP with Ipopt, to convergence: the same multiple-shooting
// variables (x_0, u_0, ..., x_N), gap constraints F(x_k, u_k, p) - x_{k+1} = 0 with the
// integrator's AutoDiff Jacobians, the same least-squares costs and box bounds. The Hessian of
// the Lagrangian is Ipopt's limited-memory (L-BFGS) approximation, so no second derivatives
// are needed. Ipopt prints nothing (print_level 0, sb yes).
//
// Ipopt allocates during a solve: this is a yardstick and an offline solver, not a tick-path
// one.

#include <memory>

#include "furrow/ocp/ocp_solve_result.hpp"
#include "furrow/ocp/shooting_ocp.hpp"
#include "furrow/ocp/shooting_trajectory.hpp"

namespace furrow::ocp {

struct IpoptOptions {
  int max_iterations = 1000;
  double tolerance = 1e-10;  ///< Ipopt's `tol` (scaled NLP error).
  int lbfgs_memory = 20;     ///< limited_memory_max_history.
};

class IpoptOcpSolver {
 public:
  /// Throws std::invalid_argument for options out of range, std::runtime_error when Ipopt
  /// cannot be initialised. `ocp` must outlive the solver.
  explicit IpoptOcpSolver(ShootingOcp& ocp, const IpoptOptions& options = {});
  ~IpoptOcpSolver();
  IpoptOcpSolver(const IpoptOcpSolver&) = delete;
  IpoptOcpSolver& operator=(const IpoptOcpSolver&) = delete;

  /// InitialState::fixed: x_0 = x_hat. `trajectory` is the initial guess on entry and, when the
  /// result is usable, the solution on return (untouched otherwise).
  OcpSolveResult solve(const Eigen::Ref<const Eigen::VectorXd>& x_hat,
                       ShootingTrajectory& trajectory) noexcept;
  /// InitialState::free_with_arrival_cost.
  OcpSolveResult solve(ShootingTrajectory& trajectory) noexcept;

 private:
  struct Impl;
  OcpSolveResult run(const Eigen::Ref<const Eigen::VectorXd>* x_hat,
                     ShootingTrajectory& trajectory) noexcept;
  std::unique_ptr<Impl> impl_;
};

}  // namespace furrow::ocp
