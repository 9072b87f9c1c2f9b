#include "furrow/ocp/rti_solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

namespace furrow::ocp {

namespace {
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) noexcept {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

/// v[k] = v[k + 1] for every k, the last one kept: storage rotates by swaps, nothing allocates.
void shift_one_stage(std::vector<Eigen::VectorXd>& v) noexcept {
  for (std::size_t k = 0; k + 1 < v.size(); ++k) v[k].swap(v[k + 1]);
  if (v.size() >= 2) v[v.size() - 1] = v[v.size() - 2];
}

/// Multipliers on the central path at mu = 1 for the distances to the bounds of a zero step,
/// floored at 1 as riccati_ipm's cold start floors its slacks.
void centred_multipliers(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                         Eigen::VectorXd& lam_lower, Eigen::VectorXd& lam_upper) noexcept {
  for (Eigen::Index i = 0; i < lower.size(); ++i) {
    lam_lower[i] = std::isfinite(lower[i]) ? 1.0 / std::max(-lower[i], 1.0) : 0.0;
    lam_upper[i] = std::isfinite(upper[i]) ? 1.0 / std::max(upper[i], 1.0) : 0.0;
  }
}

// Eigen's allFinite()/hasNaN() reduce coefficient by coefficient through comparisons; these
// sums vectorise (x * 0 is NaN exactly when x is infinite or NaN) and cost a few percent of
// prepare() instead of a quarter of it.
template <class Vectors>
bool all_finite(const Vectors& vectors) noexcept {
  double zero = 0.0;
  for (const auto& v : vectors) zero += (v.array() * 0.0).sum();
  return zero == 0.0;
}

// Bounds may hold +-infinity on purpose; only NaN is an error there.
template <class Vectors>
bool no_nan(const Vectors& vectors) noexcept {
  bool nan = false;
  for (const auto& v : vectors) {
    for (Eigen::Index i = 0; i < v.size(); ++i) nan = nan || std::isnan(v.data()[i]);
  }
  return !nan;
}

}  // namespace

RtiSolver::RtiSolver(ShootingOcp& ocp, std::unique_ptr<OcpQpSolver> qp_solver,
                     const QpSolverOptions& qp_options, const RtiOptions& options)
    : ocp_(ocp), qp_solver_(std::move(qp_solver)), options_(options) {
  if (!qp_solver_) throw std::invalid_argument("RtiSolver: the QP solver is null");
  if (!(options_.input_regularization >= 0.0)) {
    throw std::invalid_argument("RtiSolver: input_regularization must be >= 0");
  }
  if (options_.active_set_corrections < 0) {
    throw std::invalid_argument("RtiSolver: active_set_corrections must be >= 0");
  }
  if (options_.prepare_corrections < 0) {
    throw std::invalid_argument("RtiSolver: prepare_corrections must be >= 0");
  }
  const int n = ocp_.horizon();
  const int nx = ocp_.state_size();
  const int nu = ocp_.input_size();
  const OcpQpDimensions dims{n, nx, nu};
  qp_ = OcpQp(dims);
  qp_solution_ = OcpQpSolution(dims);
  iterate_ = ShootingTrajectory(n, nx, nu);
  qp_.initial_state_fixed = ocp_.initial_state() == InitialState::fixed;

  const LeastSquaresCost& stage = ocp_.stage_cost();
  const LeastSquaresCost& terminal = ocp_.terminal_cost();
  const Eigen::MatrixXd stage_gradient_x = 2.0 * stage.state_map().transpose() * stage.weight();
  const Eigen::MatrixXd stage_gradient_u = 2.0 * stage.input_map().transpose() * stage.weight();
  const Eigen::MatrixXd terminal_gradient_x =
      2.0 * terminal.state_map().transpose() * terminal.weight();
  stage_hessian_xx_ = stage_gradient_x * stage.state_map();
  stage_hessian_ux_ = stage_gradient_u * stage.state_map();
  stage_hessian_uu_ = stage_gradient_u * stage.input_map();
  stage_hessian_uu_.diagonal().array() += options_.input_regularization;
  terminal_hessian_ = terminal_gradient_x * terminal.state_map();
  // Exact zeros only: the products below then form the same sums in the same order.
  stage_gradient_x_ = stage_gradient_x.sparseView(0.0, 0.0);
  stage_gradient_u_ = stage_gradient_u.sparseView(0.0, 0.0);
  terminal_gradient_x_ = terminal_gradient_x.sparseView(0.0, 0.0);
  constant_hessians_finite_ = stage_hessian_xx_.allFinite() && stage_hessian_ux_.allFinite() &&
                              stage_hessian_uu_.allFinite() && terminal_hessian_.allFinite();
  for (int k = 0; k < n; ++k) {
    qp_.Q[k] = stage_hessian_xx_;
    qp_.S[k] = stage_hessian_ux_;
    qp_.R[k] = stage_hessian_uu_;
  }
  qp_.Q[n] = terminal_hessian_;

  stage_residual_ = Eigen::VectorXd::Zero(stage.residual_size());
  terminal_residual_ = Eigen::VectorXd::Zero(terminal.residual_size());
  next_state_ = Eigen::VectorXd::Zero(nx);
  state_difference_ = Eigen::VectorXd::Zero(nx);
  parameter_sensitivity_ = Eigen::MatrixXd::Zero(nx, ocp_.parameter_size());
  qp_warm_start_ = qp_options.warm_start;
  qp_solver_->setup(dims, qp_options);
  if (options_.prepared_active_set) {
    if (!qp_.initial_state_fixed) {
      throw std::invalid_argument("RtiSolver: prepared_active_set needs a fixed initial state");
    }
    active_set_.setup(dims, qp_options.tolerance);
    active_set_solution_ = OcpQpSolution(dims);
  }
  keep_multipliers_ = qp_warm_start_ || options_.prepared_active_set;
}

bool RtiSolver::set_iterate(const ShootingTrajectory& trajectory) noexcept {
  if (trajectory.x.size() != iterate_.x.size() || trajectory.u.size() != iterate_.u.size()) {
    return false;
  }
  for (std::size_t k = 0; k < trajectory.x.size(); ++k) {
    if (trajectory.x[k].size() != ocp_.state_size()) return false;
  }
  for (std::size_t k = 0; k < trajectory.u.size(); ++k) {
    if (trajectory.u[k].size() != ocp_.input_size()) return false;
  }
  for (std::size_t k = 0; k < trajectory.x.size(); ++k) iterate_.x[k] = trajectory.x[k];
  for (std::size_t k = 0; k < trajectory.u.size(); ++k) iterate_.u[k] = trajectory.u[k];
  prepared_ = false;
  qp_guess_valid_ = false;
  return true;
}

void RtiSolver::rollout_from(const Eigen::Ref<const Eigen::VectorXd>& initial_state) noexcept {
  iterate_.x[0] = initial_state;
  for (int k = 0; k < ocp_.horizon(); ++k) {
    ocp_.dynamics().simulate(iterate_.x[k], iterate_.u[k], ocp_.parameters, iterate_.x[k + 1]);
  }
  prepared_ = false;
  qp_guess_valid_ = false;
}

void RtiSolver::shift() noexcept {
  const int n = ocp_.horizon();
  // Swapping rotates storage without copying or allocating.
  for (int k = 0; k < n; ++k) iterate_.x[k].swap(iterate_.x[k + 1]);
  for (int k = 0; k + 1 < n; ++k) iterate_.u[k].swap(iterate_.u[k + 1]);
  if (options_.shift_tail == ShiftTail::zero_input) {
    iterate_.u[n - 1].setZero();
  } else if (n >= 2) {
    iterate_.u[n - 1] = iterate_.u[n - 2];
  }  // With n == 1 the single input is already the one to repeat.
  ocp_.dynamics().simulate(iterate_.x[n - 1], iterate_.u[n - 1], ocp_.parameters, iterate_.x[n]);
  prepared_ = false;
  if (keep_multipliers_ && qp_guess_valid_) shift_qp_multipliers();
}

void RtiSolver::shift_qp_multipliers() noexcept {
  shift_one_stage(qp_solution_.pi);
  shift_one_stage(qp_solution_.lam_x_lower);
  shift_one_stage(qp_solution_.lam_x_upper);
  shift_one_stage(qp_solution_.lam_u_lower);
  shift_one_stage(qp_solution_.lam_u_upper);
}

void RtiSolver::centre_qp_multipliers() noexcept {
  for (auto& pi : qp_solution_.pi) pi.setZero();
  for (std::size_t k = 0; k < qp_.x_lower.size(); ++k) {
    centred_multipliers(qp_.x_lower[k], qp_.x_upper[k], qp_solution_.lam_x_lower[k],
                        qp_solution_.lam_x_upper[k]);
  }
  for (std::size_t k = 0; k < qp_.u_lower.size(); ++k) {
    centred_multipliers(qp_.u_lower[k], qp_.u_upper[k], qp_solution_.lam_u_lower[k],
                        qp_solution_.lam_u_upper[k]);
  }
}

PrepareResult RtiSolver::prepare() noexcept {
  const Clock::time_point start = Clock::now();
  PrepareResult result;
  prepared_ = false;
  if (!ocp_.sizes_intact()) {
    result.termination = OcpTermination::invalid_input;
    result.message = "problem data were resized after setup";
  } else if (!ocp_.bounds_consistent()) {
    result.termination = OcpTermination::infeasible;
    result.message = "a lower bound exceeds its upper bound";
  } else if (!ocp_.parameters.allFinite() || !iterate_.all_finite() ||
             !all_finite(ocp_.stage_reference) || !ocp_.terminal_reference.allFinite()) {
    result.termination = OcpTermination::non_finite;
    result.message = "parameters, references or the iterate are not finite";
  } else {
    const int n = ocp_.horizon();
    const bool fixed = ocp_.initial_state() == InitialState::fixed;
    DiscreteDynamics& dynamics = ocp_.dynamics();
    linearisation_cost_ = 0.0;
    for (int k = 0; k < n; ++k) {
      dynamics.linearize(iterate_.x[k], iterate_.u[k], ocp_.parameters, next_state_, qp_.A[k],
                         qp_.B[k], parameter_sensitivity_);
      qp_.b[k] = next_state_ - iterate_.x[k + 1];
      ocp_.stage_cost().residual(iterate_.x[k], iterate_.u[k], ocp_.stage_reference[k],
                                 stage_residual_);
      linearisation_cost_ += ocp_.stage_cost().weighted_square(stage_residual_);
      qp_.q[k].noalias() = stage_gradient_x_ * stage_residual_;
      qp_.r[k].noalias() = stage_gradient_u_ * stage_residual_;
      qp_.x_lower[k] = ocp_.x_lower[k] - iterate_.x[k];
      qp_.x_upper[k] = ocp_.x_upper[k] - iterate_.x[k];
      qp_.u_lower[k] = ocp_.u_lower[k] - iterate_.u[k];
      qp_.u_upper[k] = ocp_.u_upper[k] - iterate_.u[k];
    }
    ocp_.terminal_cost().residual(iterate_.x[n], Eigen::VectorXd(), ocp_.terminal_reference,
                                  terminal_residual_);
    linearisation_cost_ += ocp_.terminal_cost().weighted_square(terminal_residual_);
    qp_.q[n].noalias() = terminal_gradient_x_ * terminal_residual_;
    qp_.x_lower[n] = ocp_.x_lower[n] - iterate_.x[n];
    qp_.x_upper[n] = ocp_.x_upper[n] - iterate_.x[n];
    if (fixed) {
      // x_0 is pinned by the initial-state constraint; its bounds would only conflict.
      qp_.x_lower[0].setConstant(-kInfinity);
      qp_.x_upper[0].setConstant(kInfinity);
    } else {
      qp_.Q[0] = stage_hessian_xx_ + 2.0 * ocp_.arrival_weight;
      state_difference_ = iterate_.x[0] - ocp_.arrival_state;
      qp_.q[0].noalias() += 2.0 * ocp_.arrival_weight * state_difference_;
      next_state_.noalias() = ocp_.arrival_weight * state_difference_;  // As scratch.
      linearisation_cost_ += state_difference_.dot(next_state_);
    }
    if (!qp_data_finite()) {
      result.termination = OcpTermination::non_finite;
      result.message = "integration or linearisation produced a non-finite value";
    } else {
      result.termination = OcpTermination::converged;
      prepared_ = true;
    }
  }
  prepare_active_set();
  result.time_s = seconds_since(start);
  return result;
}

void RtiSolver::prepare_active_set() noexcept {
  active_set_prepare_ = ActiveSetPrepareResult{};
  active_set_.invalidate();
  if (!options_.prepared_active_set || !prepared_) return;
  // A usable iterate stopped by the time budget is a guess of the active set too: the check in
  // feedback() accepts it only where it is the QP's solution, and corrects it where not. Its
  // alternative is a cold start, which the budget stops again (docs/nmpc.md "The RTI split").
  const bool stopped_usable = last_qp_status_ == QpStatus::max_time_reached;
  if (!qp_guess_valid_ || !(last_qp_status_ == QpStatus::converged || stopped_usable)) {
    active_set_prepare_.message = "no usable previous QP solution to take the active set from";
    return;
  }
  // The iterate holds the last step: the guess is a zero step with the shifted multipliers.
  for (auto& dx : qp_solution_.x) dx.setZero();
  for (auto& du : qp_solution_.u) du.setZero();
  active_set_prepare_ = active_set_.prepare(qp_, qp_solution_);
  if (active_set_prepare_.ready() && options_.prepare_corrections > 0) correct_at_prediction();
}

void RtiSolver::correct_at_prediction() noexcept {
  // The estimate is not known yet; the iterate's x_0 is its prediction. feedback() sets the
  // initial state again before it reads it.
  qp_.initial_state.setZero();
  ActiveSetFeedbackResult checked = active_set_.feedback(qp_, active_set_solution_);
  for (int corrections = 0; (checked.check == ActiveSetCheck::bound_violated ||
                             checked.check == ActiveSetCheck::wrong_multiplier_sign) &&
                            corrections < options_.prepare_corrections;
       ++corrections) {
    checked = active_set_.correct(qp_, active_set_solution_);
  }
  // A failed correction leaves no factorisation: feedback() goes to the backend as without one.
}

QpSolveReport RtiSolver::solve_qp(FeedbackPath& path) noexcept {
  path = FeedbackPath::qp_backend;
  active_set_check_ = ActiveSetFeedbackResult{};
  if (active_set_.prepared()) {
    active_set_check_ = active_set_.feedback(qp_, active_set_solution_);
    int corrections = 0;
    // A check that failed on a bound or a multiplier sign can be corrected; a non-finite roll-out
    // or a failed factorisation (not_prepared) cannot.
    while ((active_set_check_.check == ActiveSetCheck::bound_violated ||
            active_set_check_.check == ActiveSetCheck::wrong_multiplier_sign) &&
           corrections < options_.active_set_corrections) {
      ++corrections;
      active_set_check_ = active_set_.correct(qp_, active_set_solution_);
    }
    active_set_.invalidate();  // The factorisation belongs to this QP alone.
    if (active_set_check_.accepted()) {
      // Swapping moves the vectors' storage: nothing is copied or allocated.
      std::swap(qp_solution_, active_set_solution_);
      path =
          corrections == 0 ? FeedbackPath::prepared_active_set : FeedbackPath::corrected_active_set;
      QpSolveReport report;
      report.iterations = corrections;
      report.status = QpStatus::converged;
      report.kkt_residual =
          std::max(active_set_check_.bound_violation, active_set_check_.multiplier_violation);
      report.objective = active_set_check_.objective;
      report.message = "converged on the prepared active set";
      report.solution_usable = true;
      return report;
    }
    path = FeedbackPath::qp_backend_after_check;
  }
  if (qp_warm_start_) {
    // The iterate already holds the last step: the new one starts at zero.
    for (auto& dx : qp_solution_.x) dx.setZero();
    for (auto& du : qp_solution_.u) du.setZero();
    if (!qp_guess_valid_) centre_qp_multipliers();
  }
  return qp_solver_->solve(qp_, qp_solution_);
}

bool RtiSolver::qp_data_finite() const noexcept {
  // Q, S, R are the constant Hessian but for a free initial state's Q_0.
  const bool hessians_finite = constant_hessians_finite_ &&
                               (qp_.initial_state_fixed || (qp_.Q[0].array() * 0.0).sum() == 0.0);
  return hessians_finite && all_finite(qp_.A) && all_finite(qp_.B) && all_finite(qp_.b) &&
         all_finite(qp_.q) && all_finite(qp_.r) && no_nan(qp_.x_lower) && no_nan(qp_.x_upper) &&
         no_nan(qp_.u_lower) && no_nan(qp_.u_upper);
}

OcpSolveResult RtiSolver::feedback(const Eigen::Ref<const Eigen::VectorXd>& x_hat) noexcept {
  return solve_and_step(&x_hat);
}

OcpSolveResult RtiSolver::feedback() noexcept {
  return solve_and_step(nullptr);
}

OcpSolveResult RtiSolver::solve_and_step(const Eigen::Ref<const Eigen::VectorXd>* x_hat) noexcept {
  const Clock::time_point start = Clock::now();
  OcpSolveResult result;
  const bool fixed = ocp_.initial_state() == InitialState::fixed;
  if (!prepared_) {
    result.termination = OcpTermination::invalid_input;
    result.message = "feedback without a preceding prepare";
  } else if (fixed != (x_hat != nullptr)) {
    result.termination = OcpTermination::invalid_input;
    result.message =
        fixed ? "a fixed initial state needs x_hat" : "a free initial state takes no x_hat";
  } else if (x_hat != nullptr && x_hat->size() != ocp_.state_size()) {
    result.termination = OcpTermination::invalid_input;
    result.message = "x_hat has the wrong size";
  } else if (x_hat != nullptr && !x_hat->allFinite()) {
    result.termination = OcpTermination::non_finite;
    result.message = "x_hat is not finite";
  } else {
    if (x_hat != nullptr) qp_.initial_state = *x_hat - iterate_.x[0];
    const QpSolveReport report = solve_qp(result.path);
    qp_guess_valid_ = report.solution_usable;
    last_qp_status_ = report.status;
    result.termination = termination_from(report.status);
    result.iterations = report.iterations;
    result.kkt_residual = report.kkt_residual;
    result.message = report.message;
    if (!report.solution_usable) {
      if (result.termination == OcpTermination::converged) {
        result.termination = OcpTermination::numerical_error;
      }
      if (result.message.empty()) result.message = "the QP solution is not usable";
    } else if (!all_finite(qp_solution_.x) || !all_finite(qp_solution_.u)) {
      qp_guess_valid_ = false;
      result.termination = OcpTermination::non_finite;
      result.message = "the QP step is not finite";
    } else {
      for (std::size_t k = 0; k < iterate_.x.size(); ++k) iterate_.x[k] += qp_solution_.x[k];
      double step_squared = 0.0;
      for (std::size_t k = 0; k < iterate_.u.size(); ++k) {
        iterate_.u[k] += qp_solution_.u[k];
        step_squared += qp_solution_.u[k].squaredNorm();
      }
      // The residuals are linear and the Gauss-Newton Hessian is exact, so the cost at the new
      // iterate is the linearisation point's plus the QP objective of the step (less the input
      // regularisation, which is in the QP but not in the cost): ocp.objective() without a
      // second pass over the horizon.
      result.cost = linearisation_cost_ + report.objective -
                    0.5 * options_.input_regularization * step_squared;
      result.usable = std::isfinite(result.cost);
      if (!result.usable) {
        result.termination = OcpTermination::non_finite;
        result.message = "the cost is not finite";
      }
    }
    // The QP was linearised at the old iterate: a new prepare() is due either way.
    prepared_ = false;
  }
  result.time_s = seconds_since(start);
  return result;
}

}  // namespace furrow::ocp
