#include "furrow/lmpc/lmpc_qp.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <stdexcept>

namespace furrow::lmpc {

namespace {
constexpr int kNx = kAugmentedStateSize;
constexpr int kNu = kVirtualInputSize;
/// (position, velocity) of each axis in z; its realised input, last command and drift follow
/// z in xi, one block of kNu each.
constexpr int kAxes[kNu][2] = {{z::xt, z::vxt}, {z::yt, z::vyt}, {z::xi, z::vxi}, {z::yi, z::vyi}};
constexpr int realised(int axis) {
  return kLinearStateSize + axis;
}
constexpr int command(int axis) {
  return kLinearStateSize + kNu + axis;
}
constexpr int drift(int axis) {
  return kLinearStateSize + 2 * kNu + axis;
}
/// An interior point's multipliers never reach 0; at its 1e-8 residual an inactive bound's
/// multiplier is ~1e-8 / slack, an active one of the LMPC's ~1e-2 or more.
constexpr double kIpmActiveMultiplier = 1e-6;

/// xi_{k+1} = a xi_k + b du_k for the lagged axes (lmpc_qp.hpp).
void stage_dynamics(const AxisModels& axes, double period_s, Eigen::MatrixXd& a,
                    Eigen::MatrixXd& b) {
  a.setZero(kNx, kNx);
  b.setZero(kNx, kNu);
  for (int j = 0; j < kNu; ++j) {
    const int states[3] = {kAxes[j][0], kAxes[j][1], realised(j)};
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) a(states[r], states[c]) = axes[j].A(r, c);
      // c_k = c_k-1 + du_k drives the axis.
      a(states[r], command(j)) = axes[j].B(r);
      b(states[r], j) = axes[j].B(r);
    }
    a(command(j), command(j)) = 1.0;
    b(command(j), j) = 1.0;
    // p' = s + d with the drift d constant over the horizon.
    a(kAxes[j][0], drift(j)) = period_s;
    a(drift(j), drift(j)) = 1.0;
  }
}
}  // namespace

AxisModels without_lag(const DiscreteLinearModel& model) {
  AxisModels axes;
  for (int j = 0; j < kNu; ++j) {
    LaggedAxisModel& m = axes[j];
    m.A(0, 0) = model.A(kAxes[j][0], kAxes[j][0]);
    m.A(0, 1) = model.A(kAxes[j][0], kAxes[j][1]);
    m.A(1, 1) = model.A(kAxes[j][1], kAxes[j][1]);
    m.B << model.B(kAxes[j][0], j), model.B(kAxes[j][1], j), 1.0;
  }
  return axes;
}

LmpcQp::LmpcQp(const AxisModels& axes, int horizon, double period_s, const LmpcSettings& settings)
    : qp_(ocp::OcpQpDimensions{horizon, kNx, kNu}),
      solution_(ocp::OcpQpDimensions{horizon, kNx, kNu}) {
  if (settings.qp_solver != kActiveSetSolver) {
    solver_ = ocp::make_qp_solver(settings.qp_solver);
    if (!solver_)
      throw std::invalid_argument("qp_solver: unknown solver '" + settings.qp_solver + "'");
  }
  unconstrained_first_ = settings.unconstrained_first;
  warm_start_ = settings.warm_start;
  max_velocity_mps_ = settings.max_velocity_mps;
  build_stages(axes, period_s, settings);
  condense();
  row_lower_.setConstant(kRowsPerStage * horizon, -ocp::kInfinity);
  row_upper_.setConstant(kRowsPerStage * horizon, ocp::kInfinity);
  enforce_speed_bounds(true);

  if (!solver_) {
    ocp::CondensedActiveSetOptions options;
    options.max_iterations = settings.qp_max_iterations;
    options.tolerance = settings.qp_tolerance;
    const Eigen::Index state_columns = gradient_state_.cols();
    const Eigen::Index columns = state_columns + gradient_reference_.cols();
    Eigen::MatrixXd gradient_map(gradient_state_.rows(), columns);
    gradient_map << gradient_state_, gradient_reference_;
    Eigen::MatrixXd offset_map = Eigen::MatrixXd::Zero(row_state_.rows(), columns);
    offset_map.leftCols(state_columns) = row_state_;
    active_set_ = std::make_unique<SplitCondensedQp>(hessian_, row_input_, gradient_map, offset_map,
                                                     row_lower_, row_upper_, options);
    parameters_ = Eigen::VectorXd::Zero(columns);
  } else {
    ocp::QpSolverOptions options;
    options.max_iterations = settings.qp_max_iterations;
    options.tolerance = settings.qp_tolerance;
    solver_->setup(qp_.dims, options);
  }
}

void LmpcQp::build_stages(const AxisModels& axes, double period_s, const LmpcSettings& settings) {
  stage_weight_ = LinearStateMatrix::Zero();
  for (int i = 0; i < kLinearStateSize; ++i) stage_weight_(i, i) = settings.state_weights[i];
  terminal_weight_ = settings.terminal_weight_factor * stage_weight_;
  Eigen::MatrixXd a, b;
  stage_dynamics(axes, period_s, a, b);
  Eigen::MatrixXd r = Eigen::MatrixXd::Zero(kNu, kNu);
  for (int i = 0; i < kNu; ++i) r(i, i) = settings.input_change_weights[i];
  const int horizon = qp_.dims.horizon;
  for (int k = 0; k <= horizon; ++k) {
    qp_.Q[k].setZero();
    qp_.Q[k].topLeftCorner(kLinearStateSize, kLinearStateSize) =
        k < horizon ? stage_weight_ : terminal_weight_;
    qp_.q[k].setZero();
    qp_.x_lower[k].setConstant(-ocp::kInfinity);
    qp_.x_upper[k].setConstant(ocp::kInfinity);
    if (k == horizon) break;
    qp_.A[k] = a;
    qp_.B[k] = b;
    qp_.b[k].setZero();
    qp_.S[k].setZero();
    qp_.R[k] = r;
    qp_.r[k].setZero();
    qp_.u_lower[k].setConstant(-ocp::kInfinity);
    qp_.u_upper[k].setConstant(ocp::kInfinity);
  }
  qp_.initial_state_fixed = true;
  qp_.initial_state.setZero();
}

void LmpcQp::condense() {
  const int n = qp_.dims.horizon;
  const int stacked_x = kNx * (n + 1);
  const int stacked_u = kNu * n;
  // xi = Sx xi_0 + Su du, stacked over k = 0..N.
  Eigen::MatrixXd sx = Eigen::MatrixXd::Zero(stacked_x, kNx);
  Eigen::MatrixXd su = Eigen::MatrixXd::Zero(stacked_x, stacked_u);
  sx.topRows(kNx).setIdentity();
  for (int k = 0; k < n; ++k) {
    sx.middleRows((k + 1) * kNx, kNx) = qp_.A[k] * sx.middleRows(k * kNx, kNx);
    su.middleRows((k + 1) * kNx, kNx) = qp_.A[k] * su.middleRows(k * kNx, kNx);
    su.block((k + 1) * kNx, k * kNu, kNx, kNu) = qp_.B[k];
  }
  // E maps the weighted components of z_r (the others do not enter the cost) into xi.
  reference_slot_.assign(static_cast<std::size_t>(kLinearStateSize * (n + 1)), -1);
  int slots = 0;
  for (int k = 0; k <= n; ++k) {
    for (int i = 0; i < kLinearStateSize; ++i) {
      if (qp_.Q[k](i, i) != 0.0) reference_slot_[k * kLinearStateSize + i] = slots++;
    }
  }
  Eigen::MatrixXd weight = Eigen::MatrixXd::Zero(stacked_x, stacked_x);
  Eigen::MatrixXd embed = Eigen::MatrixXd::Zero(stacked_x, slots);
  for (int k = 0; k <= n; ++k) {
    weight.block(k * kNx, k * kNx, kNx, kNx) = qp_.Q[k];
    for (int i = 0; i < kLinearStateSize; ++i) {
      const int slot = reference_slot_[k * kLinearStateSize + i];
      if (slot >= 0) embed(k * kNx + i, slot) = 1.0;
    }
  }
  Eigen::MatrixXd hessian = su.transpose() * weight * su;
  for (int k = 0; k < n; ++k) hessian.block(k * kNu, k * kNu, kNu, kNu) += qp_.R[k];
  // Cost gradient in du: Su' W (Sx xi_0 - E z_r), since q_k = -W_k E z_r,k.
  const Eigen::LLT<Eigen::MatrixXd> factor(hessian);
  if (factor.info() != Eigen::Success)
    throw std::invalid_argument("LMPC Hessian is not positive definite");
  const Eigen::MatrixXd sut_w = su.transpose() * weight;
  hessian_ = hessian;
  gradient_state_ = sut_w * sx;
  gradient_reference_ = -sut_w * embed;
  gain_state_ = -factor.solve(gradient_state_);
  gain_reference_ = -factor.solve(gradient_reference_);
  gradient_ = Eigen::VectorXd::Zero(stacked_u);
  // Stage k's rows: the speeds and the tractor's commands in xi_{k+1}, and du_k.
  row_state_.setZero(kRowsPerStage * n, kNx);
  row_input_.setZero(kRowsPerStage * n, stacked_u);
  for (int k = 0; k < n; ++k) {
    const int first = k * kRowsPerStage;
    for (int j = 0; j < kNu; ++j) {
      row_state_.row(first + row::speed + j) = sx.row((k + 1) * kNx + kAxes[j][1]);
      row_input_.row(first + row::speed + j) = su.row((k + 1) * kNx + kAxes[j][1]);
    }
    for (int j = 0; j < 2; ++j) {
      row_input_(first + row::rate + j, k * kNu + j) = 1.0;
      row_state_.row(first + row::level + j) = sx.row((k + 1) * kNx + command(j));
      row_input_.row(first + row::level + j) = su.row((k + 1) * kNx + command(j));
    }
  }
  references_ = Eigen::VectorXd::Zero(slots);
  inputs_ = Eigen::VectorXd::Zero(stacked_u);
  row_values_ = Eigen::VectorXd::Zero(kRowsPerStage * n);
}

void LmpcQp::set_reference(int stage, const LinearState& reference) noexcept {
  const LinearStateMatrix& weight = stage < qp_.dims.horizon ? stage_weight_ : terminal_weight_;
  qp_.q[stage].head<kLinearStateSize>().noalias() = -weight * reference;
  for (int i = 0; i < kLinearStateSize; ++i) {
    const int slot = reference_slot_[stage * kLinearStateSize + i];
    if (slot >= 0) references_(slot) = reference(i);
  }
}

void LmpcQp::set_input_bounds(int stage, int axis, double rate_lower, double rate_upper,
                              double level_lower, double level_upper) noexcept {
  const int first = stage * kRowsPerStage;
  row_lower_(first + row::rate + axis) = rate_lower;
  row_upper_(first + row::rate + axis) = rate_upper;
  row_lower_(first + row::level + axis) = level_lower;
  row_upper_(first + row::level + axis) = level_upper;
  // The banded form: du_k is the stage's input, c_k the command entry of xi_{k+1}.
  qp_.u_lower[stage](axis) = rate_lower;
  qp_.u_upper[stage](axis) = rate_upper;
  qp_.x_lower[stage + 1](command(axis)) = level_lower;
  qp_.x_upper[stage + 1](command(axis)) = level_upper;
  bounds_changed_ = true;
}

void LmpcQp::enforce_speed_bounds(bool enforce) noexcept {
  const double bound = enforce ? max_velocity_mps_ : ocp::kInfinity;
  for (int k = 0; k < qp_.dims.horizon; ++k) {
    for (int j = 0; j < kNu; ++j) {
      row_lower_(k * kRowsPerStage + row::speed + j) = -bound;
      row_upper_(k * kRowsPerStage + row::speed + j) = bound;
      qp_.x_lower[k + 1](kAxes[j][1]) = -bound;
      qp_.x_upper[k + 1](kAxes[j][1]) = bound;
    }
  }
  bounds_changed_ = true;
}

void LmpcQp::apply_bounds() noexcept {
  if (bounds_changed_ && active_set_) active_set_->set_bounds(row_lower_, row_upper_);
  bounds_changed_ = false;
}

bool LmpcQp::solve_unconstrained() noexcept {
  inputs_.noalias() = gain_state_ * qp_.initial_state;
  inputs_.noalias() += gain_reference_ * references_;
  row_values_.noalias() = row_state_ * qp_.initial_state;
  row_values_.noalias() += row_input_ * inputs_;
  if (!inputs_.allFinite() || (row_values_.array() > row_upper_.array()).any() ||
      (row_values_.array() < row_lower_.array()).any()) {
    return false;
  }
  const int n = qp_.dims.horizon;
  solution_.x[0] = qp_.initial_state;
  for (int k = 0; k < n; ++k) {
    solution_.u[k] = inputs_.segment<kNu>(k * kNu);
    solution_.x[k + 1].noalias() = qp_.A[k] * solution_.x[k];
    solution_.x[k + 1].noalias() += qp_.B[k] * solution_.u[k];
  }
  return true;
}

ocp::QpSolveReport LmpcQp::solve_active_set() noexcept {
  parameters_.head<kNx>() = qp_.initial_state;
  parameters_.tail(references_.size()) = references_;
  const ocp::ActiveSetStart start =
      warm_start_ ? ocp::ActiveSetStart::working_set : ocp::ActiveSetStart::cold;
  const ocp::QpSolveReport report = active_set_->solve(parameters_, start);
  if (report.solution_usable) {
    inputs_ = active_set_->solution();
    // Stage k's rows are next tick's stage k - 1.
    if (warm_start_) active_set_->shift_working_sets(kRowsPerStage);
  } else {
    active_set_->clear_working_sets();
  }
  return report;
}

double LmpcQp::largest_bound_multiplier() const noexcept {
  if (active_set_) return active_set_->multipliers().cwiseAbs().maxCoeff();
  if (last_unconstrained_) return 0.0;
  double largest = 0.0;
  for (const auto& lam : solution_.lam_x_upper) largest = std::max(largest, lam.maxCoeff());
  for (const auto& lam : solution_.lam_x_lower) largest = std::max(largest, lam.maxCoeff());
  for (const auto& lam : solution_.lam_u_upper) largest = std::max(largest, lam.maxCoeff());
  for (const auto& lam : solution_.lam_u_lower) largest = std::max(largest, lam.maxCoeff());
  return largest;
}

int LmpcQp::active_bound_count() const noexcept {
  if (active_set_) return active_set_->active_count();
  if (last_unconstrained_) return 0;
  int count = 0;
  const auto above = [](const Eigen::VectorXd& lam) {
    return static_cast<int>((lam.array() > kIpmActiveMultiplier).count());
  };
  for (int k = 0; k <= qp_.dims.horizon; ++k) {
    count += above(solution_.lam_x_upper[k]) + above(solution_.lam_x_lower[k]);
    if (k < qp_.dims.horizon)
      count += above(solution_.lam_u_upper[k]) + above(solution_.lam_u_lower[k]);
  }
  return count;
}

ocp::QpSolveReport LmpcQp::solve(const LinearState& state, const VirtualInput& realised_input,
                                 const VirtualInput& previous_command,
                                 const VirtualInput& drift_mps) noexcept {
  qp_.initial_state.head<kLinearStateSize>() = state;
  qp_.initial_state.segment<kNu>(realised(0)) = realised_input;
  qp_.initial_state.segment<kNu>(command(0)) = previous_command;
  qp_.initial_state.segment<kNu>(drift(0)) = drift_mps;
  apply_bounds();
  if (active_set_) {
    last_unconstrained_ = false;
    return solve_active_set();
  }
  last_unconstrained_ = unconstrained_first_ && solve_unconstrained();
  if (last_unconstrained_) {
    // No bound is active: the KKT conditions reduce to the condensed stationarity
    // H du + g = 0, whose residual is measured, not assumed.
    gradient_.noalias() = gradient_state_ * qp_.initial_state;
    gradient_.noalias() += gradient_reference_ * references_;
    gradient_.noalias() += hessian_ * inputs_;
    ocp::QpSolveReport report;
    report.kkt_residual = gradient_.cwiseAbs().maxCoeff();
    report.status = ocp::QpStatus::converged;
    report.iterations = 0;
    report.solution_usable = true;
    report.message = "unconstrained optimum within all bounds";
    return report;
  }
  const ocp::QpSolveReport report = solver_->solve(qp_, solution_);
  for (int k = 0; k < qp_.dims.horizon; ++k) inputs_.segment<kNu>(k * kNu) = solution_.u[k];
  return report;
}

VirtualInput LmpcQp::first_input() const noexcept {
  return qp_.initial_state.segment<kNu>(command(0)) + inputs_.head<kNu>();
}

}  // namespace furrow::lmpc
