#pragma once
// Eq. (13) as a banded OCP QP. The cost is on the change of u_z, so the stage state is
// augmented with the previous virtual input: xi_k = (z_k, u_z,k-1) (nx = 12), the decision is
// du_k = u_z,k - u_z,k-1 (nu = 4):
//   xi_{k+1} = [A_d B_d; 0 I] xi_k + [B_d; I] du_k
//   min sum_{k<N} 0.5 |z_k - z_r,k|^2_Q + 0.5 |du_k|^2_R + 0.5 |z_N - z_r,N|^2_S
//   s.t. |z3|, |z4|, |z7|, |z8| <= v_max at k = 1..N (k = 0 is the fixed estimate)
// The matrices are constant (the model is LTI); per tick only the linear cost terms
// (reference) and the initial state change. So the QP is condensed once at setup on du:
//   min 0.5 du'H du + g'du,  g = G_x xi_0 + G_r z_r,
//   s.t. -v_max - V_x xi_0 <= V_u du <= v_max - V_x xi_0     (the 4N bounded speeds)
// and solved by one of:
// - "condensed_active_set" (default): core/ocp's dual active-set solver on that condensed QP, H
//   factored and C H^-1 C' formed at setup; warm-started from the previous tick's active set
//   shifted by one stage (`warm_start`). With no bound active its answer is the unconstrained
//   optimum after zero iterations. Q, S (terminal) and R are diagonal, so the QP falls apart into
//   its four axes (SplitCondensedQp), each solved on its own.
// - "riccati_ipm", "sparse_ipm": the banded OCP QP through an interior point backend. With
//   `unconstrained_first` each solve first evaluates the precomputed unconstrained optimum and
//   checks the speed bounds along its prediction; if none is violated it is the QP's exact
//   solution (a strictly convex QP whose unconstrained minimiser is feasible), otherwise the
//   interior point solver runs.
// Only the weighted components of z_r enter g (Q and S are diagonal), so the reference is
// stored compressed to those.

#include <memory>
#include <string>
#include <vector>

#include "furrow/lmpc/linear_model.hpp"
#include "furrow/lmpc/lmpc_settings.hpp"
#include "furrow/lmpc/split_condensed_qp.hpp"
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

  /// du of the last solve, stacked (4N), from any backend.
  const Eigen::VectorXd& input_changes() const noexcept { return inputs_; }
  /// Largest multiplier of a speed bound in the last solve (0 when none is active).
  double largest_bound_multiplier() const noexcept;
  /// Speed bounds active in the last solve (interior point: multiplier above 1e-6).
  int active_bound_count() const noexcept;

  const ocp::OcpQp& qp() const noexcept { return qp_; }
  /// The banded solution of the interior point backends (and, after an unconstrained-first
  /// solve, the primal trajectory). Not filled by condensed_active_set.
  const ocp::OcpQpSolution& solution() const noexcept { return solution_; }
  /// True when the last solve was the precomputed unconstrained optimum of an interior point
  /// backend's unconstrained-first check (the multipliers are not computed then).
  bool last_solve_was_unconstrained() const noexcept { return last_unconstrained_; }
  /// The condensed active-set solver (null for the interior point backends).
  const SplitCondensedQp* active_set() const noexcept { return active_set_.get(); }

 private:
  void condense();
  bool solve_unconstrained() noexcept;
  ocp::QpSolveReport solve_active_set() noexcept;

  ocp::OcpQp qp_;
  ocp::OcpQpSolution solution_;
  std::unique_ptr<ocp::OcpQpSolver> solver_;
  std::unique_ptr<SplitCondensedQp> active_set_;
  bool warm_start_ = true;
  Eigen::VectorXd parameters_;  ///< (xi_0, weighted z_r): the condensed QP's parameter.
  LinearStateMatrix stage_weight_;
  LinearStateMatrix terminal_weight_;

  bool unconstrained_first_ = true;
  bool last_unconstrained_ = false;
  double max_velocity_mps_ = 2.0;
  /// Slot of (stage, component) of z_r in references_, -1 where the weight is 0; 8 (N+1).
  std::vector<int> reference_slot_;
  Eigen::VectorXd references_;      ///< The weighted components of z_r, stage by stage.
  Eigen::MatrixXd gain_state_;      ///< du* = gain_state_ xi_0 + gain_reference_ z_r.
  Eigen::MatrixXd gain_reference_;  ///< 4N x references_.size().
  Eigen::MatrixXd velocity_state_;  ///< Bounded speeds = velocity_state_ xi_0 + velocity_input_ du.
  Eigen::MatrixXd velocity_input_;  ///< 4N x 4N.
  Eigen::VectorXd inputs_;          ///< du stacked, 4N.
  Eigen::VectorXd velocities_;      ///< 4N.
  Eigen::MatrixXd hessian_;         ///< Condensed H, 4N x 4N.
  Eigen::MatrixXd gradient_state_;  ///< g = gradient_state_ xi_0 + gradient_reference_ z_r.
  Eigen::MatrixXd gradient_reference_;
  Eigen::VectorXd gradient_;  ///< g, or H du + g after an unconstrained-first solve.
};

}  // namespace furrow::lmpc
