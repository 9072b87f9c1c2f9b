#pragma once
// Eq. (13) as a banded OCP QP. The cost is on the change of u_z, so the stage state is
// augmented with the previous virtual input: xi_k = (z_k, u_z,k-1) (nx = 12), the decision is
// du_k = u_z,k - u_z,k-1 (nu = 4):
//   xi_{k+1} = [A_d B_d; 0 I] xi_k + [B_d; I] du_k
//   min sum_{k<N} 0.5 |z_k - z_r,k|^2_Q + 0.5 |du_k|^2_R + 0.5 |z_N - z_r,N|^2_S
//   s.t. |z3|, |z4|, |z7|, |z8| <= v_max at k = 1..N (k = 0 is the fixed estimate)
// The matrices are constant (the model is LTI); per tick only the linear cost terms
// (reference) and the initial state change. So the unconstrained optimum is an affine map of
// (xi_0, z_r), precomputed once: with `unconstrained_first` each solve evaluates it and checks
// the speed bounds along its prediction; if none is violated it is the QP's exact solution
// (a strictly convex QP whose unconstrained minimiser is feasible), otherwise the interior
// point solver runs.

#include <memory>
#include <string>

#include "furrow/lmpc/linear_model.hpp"
#include "furrow/lmpc/lmpc_settings.hpp"
#include "furrow/ocp/ocp_qp.hpp"
#include "furrow/ocp/qp_solver.hpp"

namespace furrow::lmpc {

inline constexpr int kAugmentedStateSize = kLinearStateSize + kVirtualInputSize;

class LmpcQp {
 public:
  /// Builds the QP for `horizon` intervals; throws std::invalid_argument on bad sizes or
  /// an unknown solver name.
  LmpcQp(const DiscreteLinearModel& model, int horizon, const LmpcSettings& settings);

  int horizon() const noexcept { return qp_.dims.horizon; }
  /// Sets z_r at stage k (0..N).
  void set_reference(int stage, const LinearState& reference) noexcept;
  /// Solves from z_0 = `state` with u_z,-1 = `previous_input`.
  ocp::QpSolveReport solve(const LinearState& state, const VirtualInput& previous_input) noexcept;
  /// u_z,0 of the last solve.
  VirtualInput first_input() const noexcept;

  const ocp::OcpQp& qp() const noexcept { return qp_; }
  const ocp::OcpQpSolution& solution() const noexcept { return solution_; }
  /// True when the last solve was the precomputed unconstrained optimum (then solution()
  /// holds its primal trajectory; the multipliers are not computed).
  bool last_solve_was_unconstrained() const noexcept { return last_unconstrained_; }

 private:
  void condense(const LmpcSettings& settings);
  bool solve_unconstrained() noexcept;

  ocp::OcpQp qp_;
  ocp::OcpQpSolution solution_;
  std::unique_ptr<ocp::OcpQpSolver> solver_;
  LinearStateMatrix stage_weight_;
  LinearStateMatrix terminal_weight_;

  bool unconstrained_first_ = true;
  bool last_unconstrained_ = false;
  double max_velocity_mps_ = 2.0;
  Eigen::VectorXd references_;      ///< z_r stacked, 8 (N+1).
  Eigen::MatrixXd gain_state_;      ///< du* = gain_state_ xi_0 + gain_reference_ z_r.
  Eigen::MatrixXd gain_reference_;  ///< 4N x 8(N+1).
  Eigen::MatrixXd velocity_state_;  ///< Bounded speeds = velocity_state_ xi_0 + velocity_input_ du.
  Eigen::MatrixXd velocity_input_;  ///< 4N x 4N.
  Eigen::VectorXd inputs_;          ///< du stacked, 4N.
  Eigen::VectorXd velocities_;      ///< 4N.
  Eigen::MatrixXd hessian_;         ///< Condensed H, 4N x 4N.
  Eigen::MatrixXd gradient_state_;  ///< g = gradient_state_ xi_0 + gradient_reference_ z_r.
  Eigen::MatrixXd gradient_reference_;
  Eigen::VectorXd gradient_;  ///< H du + g of the last unconstrained solve.
};

}  // namespace furrow::lmpc
