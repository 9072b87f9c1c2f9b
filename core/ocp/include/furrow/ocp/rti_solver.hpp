#pragma once
// Gauss-Newton real-time iteration (Diehl's RTI, as ACADO/acados run it) on a ShootingOcp:
//
//   prepare()        integrate every interval with sensitivities at the current iterate,
//                    evaluate the least-squares residuals and bounds and assemble the OcpQp
//                    in deltas (dx, du): everything that does not need the new estimate;
//   feedback(x_hat)  set dx_0 = x_hat - x_0, solve the QP, add the full step to the iterate;
//                    the first input is then iterate().u[0];
//   shift()          warm start for the next sample: move every node one interval ahead and
//                    integrate the last one.
//
// With qp_options.warm_start the QP starts near its solution: a zero step (the iterate already
// holds the last one) and the last QP's multipliers pi and bound multipliers, moved one stage
// ahead by every shift() along with the nodes. Without a usable previous QP solution (before
// the first feedback, after a failed one, set_iterate(), rollout_from() or
// discard_qp_warm_start()) the multipliers are centred on the bounds instead, as a cold start
// does.
//
// With RtiOptions::prepared_active_set (fixed initial state only) prepare() also takes the
// active set of the last QP solution, shifted, and factorises the QP with those bounds as
// equalities (ActiveSetRiccati): the QP step is then an affine map of dx_0. feedback() rolls
// it out and checks that the inactive bounds hold and the active bounds' multipliers are
// nonnegative; if so the step is the QP's solution (FeedbackPath::prepared_active_set, no
// backend iteration). Otherwise up to RtiOptions::active_set_corrections primal-dual
// active-set steps follow (a bound is active where its multiplier exceeds the rolled-out
// solution's distance from it; each a new factorisation and roll-out, checked in the same way:
// FeedbackPath::corrected_active_set), and only when none passes the backend solves the QP from
// its usual start (FeedbackPath::qp_backend_after_check). An accepted step is always the QP's
// solution: the check is the QP's KKT conditions. With RtiOptions::prepare_corrections the same
// steps run in prepare() first, at the predicted initial state (dx_0 = 0).
//
// Construction sizes all memory (QP, solution, scratch); prepare(), feedback() and shift()
// allocate nothing (if the QP backend allocates nothing), never throw, and report through
// typed results. A failed feedback leaves the iterate untouched.

#include <Eigen/SparseCore>
#include <memory>

#include "furrow/ocp/active_set_riccati.hpp"
#include "furrow/ocp/ocp_qp.hpp"
#include "furrow/ocp/ocp_solve_result.hpp"
#include "furrow/ocp/qp_solver.hpp"
#include "furrow/ocp/shooting_ocp.hpp"
#include "furrow/ocp/shooting_trajectory.hpp"

namespace furrow::ocp {

/// What shift() puts on the last interval.
enum class ShiftTail {
  repeat_last_input,  ///< u_{N-1} stays (absolute inputs).
  zero_input,         ///< u_{N-1} = 0 (input-rate formulations: hold the applied input).
};

struct RtiOptions {
  ShiftTail shift_tail = ShiftTail::repeat_last_input;
  /// Added to the diagonal of every R_k (Levenberg-Marquardt), for costs that do not weight
  /// every input.
  double input_regularization = 0.0;
  /// Solve each QP first for the last solution's active set, factorised in prepare() (see
  /// above); the backend only when that solution fails its check. Fixed initial states only.
  bool prepared_active_set = false;
  /// Primal-dual active-set steps feedback() may take when the prepared active set fails its
  /// check, before the backend takes over (>= 0).
  int active_set_corrections = 0;
  /// Active-set steps prepare() may take at the predicted initial state (dx_0 = 0, the shifted
  /// iterate's x_0) after factorising the shifted active set (>= 0): where the shift alone
  /// changes the active set, feedback() then starts from the corrected one, and a feedback whose
  /// estimate lands on the prediction needs no correction. Each costs a roll-out and the
  /// factorisation of the stages whose active set changed.
  int prepare_corrections = 0;
};

class RtiSolver {
 public:
  /// Throws std::invalid_argument for a null backend or a negative regularisation. `ocp`
  /// must outlive the solver; its costs are read here (the Hessian is constant for
  /// least-squares costs), its references, parameters, bounds and arrival cost on prepare().
  RtiSolver(ShootingOcp& ocp, std::unique_ptr<OcpQpSolver> qp_solver,
            const QpSolverOptions& qp_options, const RtiOptions& options = {});

  /// Replaces the iterate (sizes must match; otherwise false and nothing changes).
  bool set_iterate(const ShootingTrajectory& trajectory) noexcept;
  /// x_0 = initial_state and x_{k+1} = F(x_k, u_k, p) with the iterate's inputs: a guess
  /// without gaps, e.g. after a start or a jump of the estimate.
  void rollout_from(const Eigen::Ref<const Eigen::VectorXd>& initial_state) noexcept;
  void shift() noexcept;
  /// The next QP starts from centred multipliers instead of the last QP's; for callers that
  /// rebuild the guess through mutable_iterate().
  void discard_qp_warm_start() noexcept { qp_guess_valid_ = false; }

  PrepareResult prepare() noexcept;
  /// For InitialState::fixed.
  OcpSolveResult feedback(const Eigen::Ref<const Eigen::VectorXd>& x_hat) noexcept;
  /// For InitialState::free_with_arrival_cost.
  OcpSolveResult feedback() noexcept;

  bool prepared() const noexcept { return prepared_; }
  const ShootingTrajectory& iterate() const noexcept { return iterate_; }
  ShootingTrajectory& mutable_iterate() noexcept { return iterate_; }
  /// The QP of the last prepare() (initial_state as of the last feedback()).
  const OcpQp& qp() const noexcept { return qp_; }
  const OcpQpSolution& qp_solution() const noexcept { return qp_solution_; }
  const ShootingOcp& ocp() const noexcept { return ocp_; }
  std::string_view qp_solver_name() const noexcept { return qp_solver_->name(); }
  /// QpStatus of the last feedback's QP (converged before the first one).
  QpStatus last_qp_status() const noexcept { return last_qp_status_; }
  /// The prepared active set of the last prepare() (invalid_input when it took none) and the
  /// check of the last feedback() (not_prepared when it had none).
  const ActiveSetPrepareResult& last_active_set_prepare() const noexcept {
    return active_set_prepare_;
  }
  const ActiveSetFeedbackResult& last_active_set_check() const noexcept {
    return active_set_check_;
  }

 private:
  OcpSolveResult solve_and_step(const Eigen::Ref<const Eigen::VectorXd>* x_hat) noexcept;
  /// The QP step: the prepared active set's when it passes its check, else the backend's.
  QpSolveReport solve_qp(FeedbackPath& path) noexcept;
  void prepare_active_set() noexcept;
  void correct_at_prediction() noexcept;
  bool qp_data_finite() const noexcept;
  void shift_qp_multipliers() noexcept;
  void centre_qp_multipliers() noexcept;

  ShootingOcp& ocp_;
  std::unique_ptr<OcpQpSolver> qp_solver_;
  RtiOptions options_;
  OcpQp qp_;
  OcpQpSolution qp_solution_;
  ShootingTrajectory iterate_;
  bool prepared_ = false;
  double linearisation_cost_ = 0.0;  ///< ocp.objective() at the iterate prepare() linearised at.
  QpStatus last_qp_status_ = QpStatus::converged;
  bool qp_warm_start_ = false;     ///< The backend starts from qp_solution_.
  bool qp_guess_valid_ = false;    ///< qp_solution_ holds usable multipliers of a previous QP.
  bool keep_multipliers_ = false;  ///< shift() moves them (warm start or prepared active set).

  ActiveSetRiccati active_set_;        ///< Set up with options_.prepared_active_set.
  OcpQpSolution active_set_solution_;  ///< Its solution; swapped in when it passes.
  ActiveSetPrepareResult active_set_prepare_{};
  ActiveSetFeedbackResult active_set_check_{};

  // Constant Gauss-Newton blocks and gradient maps of the least-squares costs.
  Eigen::MatrixXd stage_hessian_xx_;
  Eigen::MatrixXd stage_hessian_ux_;
  Eigen::MatrixXd stage_hessian_uu_;
  Eigen::MatrixXd terminal_hessian_;
  // The gradient maps' nonzeros: the NMPC's (a diagonal weight on selected states and inputs)
  // hold one per row, so prepare() multiplies 13 entries instead of 208 per stage.
  using SparseMap = Eigen::SparseMatrix<double, Eigen::RowMajor>;
  SparseMap stage_gradient_x_;     ///< 2 Vx' W.
  SparseMap stage_gradient_u_;     ///< 2 Vu' W.
  SparseMap terminal_gradient_x_;  ///< 2 VxN' WN.
  /// Q_k, S_k, R_k of the constant Gauss-Newton Hessian are finite (checked once, at setup);
  /// only Q_0 changes, with a free initial state's arrival weight.
  bool constant_hessians_finite_ = false;

  Eigen::VectorXd stage_residual_;
  Eigen::VectorXd terminal_residual_;
  Eigen::VectorXd next_state_;
  Eigen::VectorXd state_difference_;
  Eigen::MatrixXd parameter_sensitivity_;
};

}  // namespace furrow::ocp
