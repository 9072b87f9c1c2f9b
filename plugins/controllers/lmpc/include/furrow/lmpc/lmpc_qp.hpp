#pragma once
// Eq. (13) as a banded OCP QP, with the actuators the controller knows. The cost is on the
// change of the commanded u_z, and each axis's actuator lags its command, so the stage state is
//   xi_k = (z_k, a_k, c_k-1, d)   (nx = 20): z, the realised virtual input a, the last command
// c and the drift d, a constant velocity error of the positions the controller's observer
// learns (offset-free tracking, docs/lmpc.md); the decision du_k = c_k - c_k-1 (nu = 4); per
// axis (LaggedAxisModel, exact ZOH)
//   (p, s, a)_{k+1} = A_l (p, s, a)_k + B_l c_k + (h d, 0, 0),   c_k = c_k-1 + du_k;
//   min sum_{k<N} 0.5 |z_k - z_r,k|^2_Q + 0.5 |du_k|^2_R + 0.5 |z_N - z_r,N|^2_S
// subject to, per stage k = 0..N-1 (kRowsPerStage rows, stage-major):
//   - |z3|, |z4|, |z7|, |z8| <= v_max at k + 1 (k = 0 is the fixed estimate),
//   - the tractor's input changes du_k,0 and du_k,1 within per-solve bounds (the rate limits),
//   - the tractor's commands c_k,0 and c_k,1 within per-solve bounds (the actuators' ranges).
// The controller states the tractor's axes in its heading frame (along, across), where axis 0
// is the hydrostat's channel and axis 1 the steering's, so both bounds are boxes.
// The matrices are constant; per tick only the linear cost terms (reference), the initial state
// and the bounds change. So the QP is condensed once at setup on du:
//   min 0.5 du'H du + g'du,  g = G_x xi_0 + G_r z_r,
//   s.t. lower - V_x xi_0 <= V_u du <= upper - V_x xi_0     (kRowsPerStage N rows)
// and solved by one of:
// - "condensed_active_set" (default): core/ocp's dual active-set solver on that condensed QP, H
//   factored and C H^-1 C' formed at setup; warm-started from the previous tick's active set
//   shifted by one stage (`warm_start`). With no bound active its answer is the unconstrained
//   optimum after zero iterations. Q, S (terminal) and R are diagonal, so the QP falls apart into
//   its four axes (SplitCondensedQp), each solved on its own.
// - "riccati_ipm", "sparse_ipm": the banded OCP QP through an interior point backend. With
//   `unconstrained_first` each solve first evaluates the precomputed unconstrained optimum and
//   checks every row along its prediction; if none is violated it is the QP's exact solution (a
//   strictly convex QP whose unconstrained minimiser is feasible), otherwise the interior point
//   solver runs.
// Only the weighted components of z_r enter g (Q and S are diagonal), so the reference is
// stored compressed to those.

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "furrow/lmpc/linear_model.hpp"
#include "furrow/lmpc/lmpc_settings.hpp"
#include "furrow/lmpc/split_condensed_qp.hpp"
#include "furrow/ocp/ocp_qp.hpp"
#include "furrow/ocp/qp_solver.hpp"

namespace furrow::lmpc {

inline constexpr int kAugmentedStateSize = kLinearStateSize + 3 * kVirtualInputSize;
/// Rows per stage: four speeds, the tractor's two input changes, its two commands.
inline constexpr int kRowsPerStage = 8;

/// Row of stage k's constraints (0..N-1) in the condensed order.
namespace row {
enum Index : int { speed = 0, rate = 4, level = 6 };
}

/// The discretised axes (x^t, y^t, x^i, y^i) with their actuators' lags.
using AxisModels = std::array<LaggedAxisModel, kVirtualInputSize>;

/// The lag-free axes of `model` (each actuator realises its command at once).
AxisModels without_lag(const DiscreteLinearModel& model);

class LmpcQp {
 public:
  /// Builds the QP for `horizon` intervals; throws std::invalid_argument on bad sizes or
  /// an unknown solver name.
  LmpcQp(const AxisModels& axes, int horizon, double period_s, const LmpcSettings& settings);
  /// Without actuator lags (at the paper's 0.2 s); the input bounds start unbounded.
  LmpcQp(const DiscreteLinearModel& model, int horizon, const LmpcSettings& settings)
      : LmpcQp(without_lag(model), horizon, 0.2, settings) {}

  int horizon() const noexcept { return qp_.dims.horizon; }
  /// Sets z_r at stage k (0..N).
  void set_reference(int stage, const LinearState& reference) noexcept;
  /// Bounds of the tractor's axis `axis` (0, 1) at stage k (0..N-1): its change du_k within
  /// [rate_lower, rate_upper], its command c_k within [level_lower, level_upper]. Unbounded
  /// until set (+-infinity allowed); the last values hold for every later solve.
  void set_input_bounds(int stage, int axis, double rate_lower, double rate_upper,
                        double level_lower, double level_upper) noexcept;
  /// Drops (false) or restores (true) the speed bounds for the solves that follow.
  void enforce_speed_bounds(bool enforce) noexcept;
  /// Solves from z_0 = `state`, the realised virtual input a_0 = `realised_input`, the last
  /// command c_-1 = `previous_command` and the drift d = `drift_mps` (per axis).
  ocp::QpSolveReport solve(const LinearState& state, const VirtualInput& realised_input,
                           const VirtualInput& previous_command,
                           const VirtualInput& drift_mps = VirtualInput::Zero()) noexcept;
  /// Actuators at their commands (a_0 = c_-1 = `previous_input`).
  ocp::QpSolveReport solve(const LinearState& state, const VirtualInput& previous_input) noexcept {
    return solve(state, previous_input, previous_input);
  }
  /// The command c_0 of the last solve.
  VirtualInput first_input() const noexcept;

  /// du of the last solve, stacked (4N), from any backend.
  const Eigen::VectorXd& input_changes() const noexcept { return inputs_; }
  /// Largest multiplier of a speed bound in the last solve (0 when none is active).
  double largest_bound_multiplier() const noexcept;
  /// Bounds active in the last solve (interior point: multiplier above 1e-6).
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
  void build_stages(const AxisModels& axes, double period_s, const LmpcSettings& settings);
  void condense();
  void apply_bounds() noexcept;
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
  bool bounds_changed_ = true;
  Eigen::VectorXd row_lower_, row_upper_;  ///< The rows' fixed bounds, kRowsPerStage N.
  /// Slot of (stage, component) of z_r in references_, -1 where the weight is 0; 8 (N+1).
  std::vector<int> reference_slot_;
  Eigen::VectorXd references_;      ///< The weighted components of z_r, stage by stage.
  Eigen::MatrixXd gain_state_;      ///< du* = gain_state_ xi_0 + gain_reference_ z_r.
  Eigen::MatrixXd gain_reference_;  ///< 4N x references_.size().
  Eigen::MatrixXd row_state_;       ///< Bounded rows = row_state_ xi_0 + row_input_ du.
  Eigen::MatrixXd row_input_;       ///< kRowsPerStage N x 4N.
  Eigen::VectorXd inputs_;          ///< du stacked, 4N.
  Eigen::VectorXd row_values_;      ///< kRowsPerStage N.
  Eigen::MatrixXd hessian_;         ///< Condensed H, 4N x 4N.
  Eigen::MatrixXd gradient_state_;  ///< g = gradient_state_ xi_0 + gradient_reference_ z_r.
  Eigen::MatrixXd gradient_reference_;
  Eigen::VectorXd gradient_;  ///< g, or H du + g after an unconstrained-first solve.
};

}  // namespace furrow::lmpc
