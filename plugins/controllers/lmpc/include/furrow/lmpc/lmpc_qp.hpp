#pragma once
// Eq. (13) as a banded OCP QP. The cost is on the change of u_z, so the stage state is
// augmented with the previous virtual input: xi_k = (z_k, u_z,k-1) (nx = 12), the decision is
// du_k = u_z,k - u_z,k-1 (nu = 4):
//   xi_{k+1} = [A_d B_d; 0 I] xi_k + [B_d; I] du_k
//   min sum_{k<N} 0.5 |z_k - z_r,k|^2_Q + 0.5 |du_k|^2_R + 0.5 |z_N - z_r,N|^2_S
//   s.t. |z3|, |z4|, |z7|, |z8| <= v_max at k = 1..N (k = 0 is the fixed estimate)
// The matrices are constant (the model is LTI); per tick only the linear cost terms
// (reference) and the initial state change.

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

 private:
  ocp::OcpQp qp_;
  ocp::OcpQpSolution solution_;
  std::unique_ptr<ocp::OcpQpSolver> solver_;
  LinearStateMatrix stage_weight_;
  LinearStateMatrix terminal_weight_;
};

}  // namespace furrow::lmpc
