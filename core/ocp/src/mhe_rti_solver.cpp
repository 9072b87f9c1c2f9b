#include "furrow/ocp/mhe_rti_solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace furrow::ocp {

namespace {
double seconds_since(std::chrono::steady_clock::time_point start) noexcept {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void clamp_into(Eigen::Ref<Eigen::VectorXd> v, const Eigen::VectorXd& lower,
                const Eigen::VectorXd& upper) noexcept {
  for (int i = 0; i < v.size(); ++i) v(i) = std::clamp(v(i), lower(i), upper(i));
}

template <class T>
void rotate_left(std::vector<T>& v) noexcept {
  // Swaps of Eigen vectors exchange their buffers: nothing is allocated.
  for (std::size_t i = 0; i + 1 < v.size(); ++i) v[i].swap(v[i + 1]);
}
}  // namespace

MheRtiSolver::MheRtiSolver(DiscreteDynamics& dynamics, int horizon, Eigen::MatrixXd output_map,
                           std::unique_ptr<OcpQpSolver> qp_solver,
                           const QpSolverOptions& qp_options, MheArrivalCostOptions arrival_options,
                           const MheRtiOptions& options)
    : dynamics_(dynamics),
      horizon_(horizon),
      nz_(dynamics.state_size()),
      nw_(dynamics.input_size()),
      ny_(static_cast<int>(output_map.rows())),
      output_map_(std::move(output_map)),
      qp_solver_(std::move(qp_solver)),
      options_(options),
      arrival_(dynamics.state_size(), dynamics.input_size(), static_cast<int>(output_map_.rows()),
               std::move(arrival_options)),
      first_measured_(horizon) {
  if (!qp_solver_) throw std::invalid_argument("MheRtiSolver: qp_solver is null");
  if (horizon_ < 1) {
    throw std::invalid_argument("MheRtiSolver: horizon must be >= 1, got " +
                                std::to_string(horizon_));
  }
  if (output_map_.cols() != nz_) {
    throw std::invalid_argument("MheRtiSolver: output_map has " +
                                std::to_string(output_map_.cols()) + " columns for " +
                                std::to_string(nz_) + " states");
  }
  if (!(options_.input_regularization >= 0.0)) {
    throw std::invalid_argument("MheRtiSolver: input_regularization must be >= 0");
  }
  const OcpQpDimensions dims{horizon_, nz_, nw_};
  qp_solver_->setup(dims, qp_options);
  qp_ = OcpQp(dims);
  qp_.initial_state_fixed = false;
  qp_solution_ = OcpQpSolution(dims);
  qp_tolerance_ = qp_options.tolerance;
  if (nz_ <= MheRecursiveQp::kMaxStates && nw_ <= MheRecursiveQp::kMaxStates) {
    recursion_ = make_mhe_recursive_qp(dims);
  }
  iterate_ = ShootingTrajectory(horizon_, nz_, nw_);
  state_lower = Eigen::VectorXd::Constant(nz_, -kInfinity);
  state_upper = Eigen::VectorXd::Constant(nz_, kInfinity);
  input_lower = Eigen::VectorXd::Constant(nw_, -kInfinity);
  input_upper = Eigen::VectorXd::Constant(nw_, kInfinity);
  node_measurement_.assign(horizon_ + 1, Eigen::VectorXd::Zero(ny_));
  node_weight_.assign(horizon_ + 1, Eigen::VectorXd::Zero(ny_));
  input_measurement_.assign(horizon_, Eigen::VectorXd::Zero(nw_));
  input_weight_.assign(horizon_, Eigen::VectorXd::Zero(nw_));
  no_parameters_ = Eigen::VectorXd::Zero(dynamics.parameter_size());
  no_parameter_sensitivity_ = Eigen::MatrixXd::Zero(nz_, dynamics.parameter_size());
  next_state_ = Eigen::VectorXd::Zero(nz_);
  output_residual_ = Eigen::VectorXd::Zero(ny_);
  arrival_gradient_ = Eigen::VectorXd::Zero(nz_);
  shift_A_ = Eigen::MatrixXd::Zero(nz_, nz_);
  shift_B_ = Eigen::MatrixXd::Zero(nz_, nw_);
  last_interval_next_ = Eigen::VectorXd::Zero(nz_);
  predicted_state_ = Eigen::VectorXd::Zero(nz_);
  predicted_step_ = Eigen::VectorXd::Zero(nz_);
  predicted_covariance_ = Eigen::MatrixXd::Zero(nz_, nz_);
  newest_covariance_ = Eigen::MatrixXd::Zero(nz_, nz_);
  expected_node_weight_ = Eigen::VectorXd::Zero(ny_);
  expected_input_weight_ = Eigen::VectorXd::Zero(nw_);
  qp_node_weight_ = Eigen::VectorXd::Zero(ny_);
  qp_input_weight_ = Eigen::VectorXd::Zero(nw_);
  newest_state_before_ = Eigen::VectorXd::Zero(nz_);
  newest_input_before_ = Eigen::VectorXd::Zero(nw_);
  output_row_start_.assign(ny_ + 1, 0);
  for (int r = 0; r < ny_; ++r) {
    for (int i = 0; i < nz_; ++i) {
      if (output_map_(r, i) == 0.0) continue;
      output_column_.push_back(i);
      output_value_.push_back(output_map_(r, i));
    }
    output_row_start_[r + 1] = static_cast<int>(output_column_.size());
  }
}

void MheRtiSolver::initialize(const Eigen::Ref<const Eigen::VectorXd>& state_guess,
                              const Eigen::Ref<const Eigen::VectorXd>& input_guess,
                              const Eigen::Ref<const Eigen::VectorXd>& arrival_state,
                              const Eigen::Ref<const Eigen::MatrixXd>& arrival_weight) noexcept {
  for (auto& z : iterate_.x) {
    z = state_guess;
    clamp_into(z, state_lower, state_upper);
  }
  for (auto& w : iterate_.u) {
    w = input_guess;
    clamp_into(w, input_lower, input_upper);
  }
  for (auto& v : node_measurement_) v.setZero();
  for (auto& v : node_weight_) v.setZero();
  for (auto& v : input_measurement_) v.setZero();
  for (auto& v : input_weight_) v.setZero();
  arrival_.reset(arrival_state, arrival_weight);
  first_measured_ = horizon_;
  prepared_ = false;
  recursion_prepared_ = false;
  predicted_ = false;
  last_interval_linearized_ = false;
  window_pending_ = false;
  window_result_ = OcpSolveResult{};
  expected_node_weight_.setZero();
  expected_input_weight_.setZero();
  newest_covariance_.setZero();
}

void MheRtiSolver::assemble_node_hessian(int node, const Eigen::VectorXd& weight) noexcept {
  // Q = 2 C'WC: the GN model of ||C z - y||^2_W, over the measured rows of C and their nonzero
  // entries only.
  Eigen::MatrixXd& Q = qp_.Q[node];
  Q.setZero();
  for (int r = 0; r < ny_; ++r) {
    if (weight(r) == 0.0) continue;
    const int begin = output_row_start_[r];
    const int end = output_row_start_[r + 1];
    const double w = 2.0 * weight(r);
    for (int e = begin; e < end; ++e) {
      const double wc = w * output_value_[e];
      for (int f = begin; f < end; ++f)
        Q(output_column_[e], output_column_[f]) += wc * output_value_[f];
    }
  }
  if (node == 0) qp_.Q[0] += 2.0 * arrival_.weight();
}

void MheRtiSolver::assemble_node_gradient(int node) noexcept {
  // q = 2 C'W (C z - y).
  const Eigen::VectorXd& z = iterate_.x[node];
  const Eigen::VectorXd& weight = node_weight_[node];
  const Eigen::VectorXd& measurement = node_measurement_[node];
  Eigen::VectorXd& q = qp_.q[node];
  q.setZero();
  for (int r = 0; r < ny_; ++r) {
    if (weight(r) == 0.0) continue;
    const int begin = output_row_start_[r];
    const int end = output_row_start_[r + 1];
    double residual = -measurement(r);
    for (int e = begin; e < end; ++e) residual += output_value_[e] * z(output_column_[e]);
    const double w = 2.0 * weight(r);
    for (int e = begin; e < end; ++e) q(output_column_[e]) += w * output_value_[e] * residual;
  }
  if (node == 0) {
    arrival_gradient_ = z - arrival_.state();
    qp_.q[0].noalias() += 2.0 * arrival_.weight() * arrival_gradient_;
  }
}

void MheRtiSolver::assemble_node_cost(int node) noexcept {
  assemble_node_hessian(node, node_weight_[node]);
  assemble_node_gradient(node);
}

void MheRtiSolver::assemble_interval_hessian(int interval, const Eigen::VectorXd& weight) noexcept {
  Eigen::MatrixXd& R = qp_.R[interval];
  qp_.S[interval].setZero();
  R.setZero();
  if (padded_interval(interval)) {
    // Before the first measurement: the input does not act (B = 0) and stays where it is.
    R.diagonal().setOnes();
    return;
  }
  R.diagonal() = 2.0 * weight.array() + options_.input_regularization;
}

void MheRtiSolver::assemble_interval_gradient(int interval) noexcept {
  Eigen::VectorXd& r = qp_.r[interval];
  if (padded_interval(interval)) {
    r.setZero();
    return;
  }
  const Eigen::VectorXd& weight = input_weight_[interval];
  r = (2.0 * weight.array() * (iterate_.u[interval] - input_measurement_[interval]).array())
          .matrix();
}

void MheRtiSolver::assemble_interval_cost(int interval) noexcept {
  assemble_interval_hessian(interval, input_weight_[interval]);
  assemble_interval_gradient(interval);
}

void MheRtiSolver::linearize_interval(int k) noexcept {
  if (padded_interval(k)) {
    qp_.A[k].setIdentity();
    qp_.B[k].setZero();
    qp_.b[k] = iterate_.x[k] - iterate_.x[k + 1];
    return;
  }
  if (k == horizon_ - 1 && last_interval_linearized_) {
    // shift() linearised this interval at this very point to predict node N.
    qp_.b[k] = last_interval_next_ - iterate_.x[k + 1];
    return;
  }
  dynamics_.linearize(iterate_.x[k], iterate_.u[k], no_parameters_, next_state_, qp_.A[k], qp_.B[k],
                      no_parameter_sensitivity_);
  qp_.b[k] = next_state_ - iterate_.x[k + 1];
}

PrepareResult MheRtiSolver::prepare() noexcept {
  const auto start = std::chrono::steady_clock::now();
  if (window_pending_) (void)complete_window();
  PrepareResult result;
  recursion_prepared_ = false;
  predicted_ = false;
  for (int k = 0; k < horizon_; ++k) {
    linearize_interval(k);
    assemble_node_cost(k);
    if (k < horizon_ - 1) assemble_interval_cost(k);
  }
  last_interval_linearized_ = false;
  for (int k = 0; k <= horizon_; ++k) {
    qp_.x_lower[k] = state_lower - iterate_.x[k];
    qp_.x_upper[k] = state_upper - iterate_.x[k];
  }
  for (int k = 0; k < horizon_; ++k) {
    qp_.u_lower[k] = input_lower - iterate_.u[k];
    qp_.u_upper[k] = input_upper - iterate_.u[k];
  }
  bool finite = true;
  for (int k = 0; k < horizon_; ++k) {
    finite = finite && qp_.A[k].allFinite() && qp_.B[k].allFinite() && qp_.b[k].allFinite();
  }
  if (!finite) {
    prepared_ = false;
    result.time_s = seconds_since(start);
    result.termination = OcpTermination::non_finite;
    result.message = "non-finite sensitivities";
    return result;
  }
  prepared_ = true;
  prepare_newest_terms();
  result.time_s = seconds_since(start);
  result.termination = OcpTermination::converged;
  return result;
}

void MheRtiSolver::prepare_newest_terms() noexcept {
  // The newest terms' matrices with the weights the last feedback had (their data are not
  // known yet: zero gradients until feedback()), so that with the same weights feedback()
  // does vector work only. Stages the newest measurement does not touch are eliminated; a
  // recursion that does not apply leaves the QP to the backend.
  qp_node_weight_ = expected_node_weight_;
  assemble_node_hessian(horizon_, qp_node_weight_);
  qp_.q[horizon_].setZero();
  qp_input_weight_ = expected_input_weight_;
  qp_interval_padded_ = padded_interval(horizon_ - 1);
  assemble_interval_hessian(horizon_ - 1, qp_input_weight_);
  qp_.r[horizon_ - 1].setZero();
  interval_factored_ = false;
  node_factored_ = false;
  if (recursion_) recursion_prepared_ = recursion_->prepare(qp_).solved();
  if (recursion_prepared_) {
    interval_factored_ = recursion_->factor_newest_interval(qp_).solved();
    node_factored_ = interval_factored_ && recursion_->factor_newest_node(qp_).solved();
  }
  window_bounds_carried_ = bounds_carried();
}

bool MheRtiSolver::bounds_carried() const noexcept {
  // A bounded state whose row of every interval is z_{k+1}(i) = z_k(i) + b_k(i) takes the same
  // value at every node after the full step, so node N's bound is every node's.
  for (int i = 0; i < nw_; ++i) {
    if (std::isfinite(input_lower(i)) || std::isfinite(input_upper(i))) return false;
  }
  for (int i = 0; i < nz_; ++i) {
    if (!std::isfinite(state_lower(i)) && !std::isfinite(state_upper(i))) continue;
    for (int k = 0; k < horizon_; ++k) {
      for (int j = 0; j < nz_; ++j) {
        if (qp_.A[k](i, j) != (i == j ? 1.0 : 0.0)) return false;
      }
      for (int j = 0; j < nw_; ++j) {
        if (qp_.B[k](i, j) != 0.0) return false;
      }
    }
  }
  return true;
}

void MheRtiSolver::refresh_newest_interval() noexcept {
  const int interval = horizon_ - 1;
  const bool padded = padded_interval(interval);
  if (padded != qp_interval_padded_ || (!padded && input_weight_[interval] != qp_input_weight_)) {
    qp_input_weight_ = input_weight_[interval];
    qp_interval_padded_ = padded;
    assemble_interval_hessian(interval, qp_input_weight_);
    interval_factored_ = false;
  }
  if (!interval_factored_ && recursion_prepared_) {
    node_factored_ = false;
    interval_factored_ = recursion_->factor_newest_interval(qp_).solved();
  }
  assemble_interval_gradient(interval);
}

void MheRtiSolver::refresh_newest_node() noexcept {
  if (node_weight_[horizon_] != qp_node_weight_) {
    qp_node_weight_ = node_weight_[horizon_];
    assemble_node_hessian(horizon_, qp_node_weight_);
    node_factored_ = false;
  }
  if (!node_factored_ && interval_factored_) {
    node_factored_ = recursion_->factor_newest_node(qp_).solved();
  }
  assemble_node_gradient(horizon_);
}

void MheRtiSolver::set_newest_node(const Eigen::Ref<const Eigen::VectorXd>& measurement,
                                   const Eigen::Ref<const Eigen::VectorXd>& weight) noexcept {
  node_measurement_[horizon_] = measurement;
  node_weight_[horizon_] = weight;
}

void MheRtiSolver::set_newest_interval(const Eigen::Ref<const Eigen::VectorXd>& measurement,
                                       const Eigen::Ref<const Eigen::VectorXd>& weight) noexcept {
  input_measurement_[horizon_ - 1] = measurement;
  input_weight_[horizon_ - 1] = weight;
}

bool MheRtiSolver::predict_newest() noexcept {
  predicted_ = false;
  if (!prepared_ || !recursion_prepared_) return false;
  refresh_newest_interval();
  if (!interval_factored_) return false;
  if (!recursion_->predict_newest(qp_, predicted_step_, predicted_covariance_).solved()) {
    return false;
  }
  predicted_state_ = iterate_.x[horizon_];
  predicted_state_ += predicted_step_;
  predicted_covariance_ *= 2.0;
  predicted_ = true;
  return true;
}

OcpSolveResult MheRtiSolver::feedback() noexcept {
  const auto start = std::chrono::steady_clock::now();
  OcpSolveResult result;
  if (!prepared_) {
    result.termination = OcpTermination::invalid_input;
    result.message = "feedback without prepare";
    return result;
  }
  prepared_ = false;
  refresh_newest_interval();
  refresh_newest_node();
  expected_node_weight_ = node_weight_[horizon_];
  expected_input_weight_ = input_weight_[horizon_ - 1];
  const bool newest_solved = solve_newest_by_recursion();
  update_newest_covariance();
  if (newest_solved && options_.defer_window_completion && window_bounds_carried_) {
    return publish_newest(start);
  }
  last_used_backend_ = !(newest_solved && complete_by_recursion());
  if (last_used_backend_) {
    ++backend_solves_;
    last_report_ = qp_solver_->solve(qp_, qp_solution_);
  }
  window_result_ = apply_step(false, start);
  return window_result_;
}

void MheRtiSolver::update_newest_covariance() noexcept {
  if (!recursion_ || !recursion_->newest_covariance(newest_covariance_)) {
    if (predicted_) newest_covariance_ = predicted_covariance_;
  } else {
    newest_covariance_ *= 2.0;
  }
}

OcpSolveResult MheRtiSolver::publish_newest(std::chrono::steady_clock::time_point start) noexcept {
  // Only node N and interval N-1 take their step now; complete_window() adds the rest. The
  // bounds elsewhere hold (bounds_carried()), so the QP's solution at node N is this one.
  OcpSolveResult result;
  result.termination = OcpTermination::converged;
  result.message = "newest node solved by the prepared recursion; the window follows";
  result.kkt_residual = std::numeric_limits<double>::quiet_NaN();
  result.cost = std::numeric_limits<double>::quiet_NaN();
  const Eigen::VectorXd& dz = qp_solution_.x[horizon_];
  const Eigen::VectorXd& dw = qp_solution_.u[horizon_ - 1];
  if (!dz.allFinite() || !dw.allFinite()) {
    // The completion cannot mend a non-finite step: the backend solves the QP now.
    last_used_backend_ = true;
    ++backend_solves_;
    last_report_ = qp_solver_->solve(qp_, qp_solution_);
    window_result_ = apply_step(false, start);
    return window_result_;
  }
  newest_state_before_ = iterate_.x[horizon_];
  newest_input_before_ = iterate_.u[horizon_ - 1];
  iterate_.x[horizon_] += dz;
  clamp_into(iterate_.x[horizon_], state_lower, state_upper);
  iterate_.u[horizon_ - 1] += dw;
  clamp_into(iterate_.u[horizon_ - 1], input_lower, input_upper);
  last_used_backend_ = false;
  window_pending_ = true;
  result.usable = true;
  result.time_s = seconds_since(start);
  return result;
}

OcpSolveResult MheRtiSolver::complete_window() noexcept {
  if (!window_pending_) return window_result_;
  const auto start = std::chrono::steady_clock::now();
  window_pending_ = false;
  if (complete_by_recursion()) {
    window_result_ = apply_step(true, start);
    return window_result_;
  }
  // The recursion's step failed the acceptance test after node N was published: the backend
  // solves the same QP from the iterate it was assembled at.
  iterate_.x[horizon_] = newest_state_before_;
  iterate_.u[horizon_ - 1] = newest_input_before_;
  ++late_corrections_;
  ++backend_solves_;
  last_used_backend_ = true;
  last_report_ = qp_solver_->solve(qp_, qp_solution_);
  window_result_ = apply_step(false, start);
  return window_result_;
}

OcpSolveResult MheRtiSolver::apply_step(bool newest_applied,
                                        std::chrono::steady_clock::time_point start) noexcept {
  OcpSolveResult result;
  result.iterations = last_report_.iterations;
  result.kkt_residual = last_report_.kkt_residual;
  result.termination = termination_from(last_report_.status);
  result.message = last_report_.message;
  bool finite = true;
  for (const auto& v : qp_solution_.x) finite = finite && v.allFinite();
  for (const auto& v : qp_solution_.u) finite = finite && v.allFinite();
  if (!last_report_.solution_usable || !finite) {
    if (last_report_.solution_usable) {
      result.termination = OcpTermination::non_finite;
      result.message = "non-finite QP step";
    }
    result.usable = false;
    result.time_s = seconds_since(start);
    return result;
  }
  const int last_node = newest_applied ? horizon_ - 1 : horizon_;
  for (int k = 0; k <= last_node; ++k) {
    iterate_.x[k] += qp_solution_.x[k];
    clamp_into(iterate_.x[k], state_lower, state_upper);
  }
  for (int k = 0; k < last_node; ++k) {
    iterate_.u[k] += qp_solution_.u[k];
    clamp_into(iterate_.u[k], input_lower, input_upper);
  }
  result.cost = window_cost();
  result.usable = true;
  result.time_s = seconds_since(start);
  return result;
}

double MheRtiSolver::window_cost() noexcept {
  // Objective of the iterate, gaps aside (they are closed to first order by the step).
  double cost = arrival_cost_value();
  for (int k = 0; k <= horizon_; ++k) {
    output_residual_.noalias() = output_map_ * iterate_.x[k];
    output_residual_ -= node_measurement_[k];
    cost += (output_residual_.array().square() * node_weight_[k].array()).sum();
    if (k < horizon_ && !padded_interval(k)) {
      cost += ((iterate_.u[k] - input_measurement_[k]).array().square() * input_weight_[k].array())
                  .sum();
    }
  }
  return cost;
}

bool MheRtiSolver::solve_newest_by_recursion() noexcept {
  if (!recursion_prepared_ || !options_.prepared_recursion || !node_factored_) return false;
  return recursion_->solve_newest(qp_, qp_solution_, qp_tolerance_).solved();
}

bool MheRtiSolver::complete_by_recursion() noexcept {
  if (!recursion_prepared_) return false;
  recursion_prepared_ = false;
  if (!recursion_->complete(qp_, qp_solution_, qp_tolerance_).solved()) return false;
  // The backend's acceptance test, so that both paths deliver the same accuracy.
  const double residual = kkt_residual(qp_, qp_solution_);
  if (!(residual <= qp_tolerance_)) return false;
  last_report_ = QpSolveReport{.status = QpStatus::converged,
                               .iterations = 0,
                               .kkt_residual = residual,
                               .objective = qp_objective(qp_, qp_solution_),
                               .message = "solved by the prepared recursion",
                               .solution_usable = true};
  return true;
}

ArrivalUpdateStatus MheRtiSolver::shift() noexcept {
  if (window_pending_) (void)complete_window();
  ArrivalUpdateStatus status = ArrivalUpdateStatus::updated;
  if (first_measured_ == 0) {
    dynamics_.linearize(iterate_.x[0], iterate_.u[0], no_parameters_, next_state_, shift_A_,
                        shift_B_, no_parameter_sensitivity_);
    status = arrival_.update(output_map_, node_measurement_[0], node_weight_[0],
                             input_measurement_[0], input_weight_[0], iterate_.x[0], iterate_.u[0],
                             next_state_, shift_A_, shift_B_, state_lower, state_upper);
  } else {
    --first_measured_;
  }
  rotate_left(node_measurement_);
  rotate_left(node_weight_);
  rotate_left(input_measurement_);
  rotate_left(input_weight_);
  node_weight_[horizon_].setZero();
  input_weight_[horizon_ - 1].setZero();
  rotate_left(iterate_.x);
  rotate_left(iterate_.u);
  if (horizon_ >= 2) iterate_.u[horizon_ - 1] = iterate_.u[horizon_ - 2];
  // The prediction's linearisation is the next prepare()'s for this interval.
  dynamics_.linearize(iterate_.x[horizon_ - 1], iterate_.u[horizon_ - 1], no_parameters_,
                      last_interval_next_, qp_.A[horizon_ - 1], qp_.B[horizon_ - 1],
                      no_parameter_sensitivity_);
  last_interval_linearized_ = true;
  if (last_interval_next_.allFinite()) {
    iterate_.x[horizon_] = last_interval_next_;
  } else {
    iterate_.x[horizon_] = iterate_.x[horizon_ - 1];
  }
  clamp_into(iterate_.x[horizon_], state_lower, state_upper);
  prepared_ = false;
  recursion_prepared_ = false;
  return status;
}

}  // namespace furrow::ocp
