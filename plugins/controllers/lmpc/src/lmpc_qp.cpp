#include "furrow/lmpc/lmpc_qp.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <stdexcept>

namespace furrow::lmpc {

namespace {
constexpr int kNx = kAugmentedStateSize;
constexpr int kNu = kVirtualInputSize;
constexpr int kBoundedVelocities[] = {z::vxt, z::vyt, z::vxi, z::vyi};
constexpr const char* kActiveSetSolver = "condensed_active_set";
/// An interior point's multipliers never reach 0; at its 1e-8 residual an inactive bound's
/// multiplier is ~1e-8 / slack, an active one of the LMPC's ~1e-2 or more.
constexpr double kIpmActiveMultiplier = 1e-6;
}  // namespace

LmpcQp::LmpcQp(const DiscreteLinearModel& model, int horizon, const LmpcSettings& settings)
    : qp_(ocp::OcpQpDimensions{horizon, kNx, kNu}),
      solution_(ocp::OcpQpDimensions{horizon, kNx, kNu}) {
  if (settings.qp_solver != kActiveSetSolver) {
    solver_ = ocp::make_qp_solver(settings.qp_solver);
    if (!solver_)
      throw std::invalid_argument("qp_solver: unknown solver '" + settings.qp_solver + "'");
  }
  stage_weight_ = LinearStateMatrix::Zero();
  for (int i = 0; i < kLinearStateSize; ++i) stage_weight_(i, i) = settings.state_weights[i];
  terminal_weight_ = settings.terminal_weight_factor * stage_weight_;

  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(kNx, kNx);
  a.topLeftCorner(kLinearStateSize, kLinearStateSize) = model.A;
  a.topRightCorner(kLinearStateSize, kNu) = model.B;
  a.bottomRightCorner(kNu, kNu).setIdentity();
  Eigen::MatrixXd b(kNx, kNu);
  b.topRows(kLinearStateSize) = model.B;
  b.bottomRows(kNu).setIdentity();
  Eigen::MatrixXd r = Eigen::MatrixXd::Zero(kNu, kNu);
  for (int i = 0; i < kNu; ++i) r(i, i) = settings.input_change_weights[i];

  for (int k = 0; k <= horizon; ++k) {
    qp_.Q[k].setZero();
    qp_.Q[k].topLeftCorner(kLinearStateSize, kLinearStateSize) =
        k < horizon ? stage_weight_ : terminal_weight_;
    qp_.q[k].setZero();
    qp_.x_lower[k].setConstant(-ocp::kInfinity);
    qp_.x_upper[k].setConstant(ocp::kInfinity);
    for (int i : kBoundedVelocities) {
      qp_.x_lower[k](i) = -settings.max_velocity_mps;
      qp_.x_upper[k](i) = settings.max_velocity_mps;
    }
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

  unconstrained_first_ = settings.unconstrained_first;
  warm_start_ = settings.warm_start;
  max_velocity_mps_ = settings.max_velocity_mps;
  condense();

  if (!solver_) {
    ocp::CondensedActiveSetOptions options;
    options.max_iterations = settings.qp_max_iterations;
    options.tolerance = settings.qp_tolerance;
    const Eigen::Index state_columns = gradient_state_.cols();
    const Eigen::Index columns = state_columns + gradient_reference_.cols();
    Eigen::MatrixXd gradient_map(gradient_state_.rows(), columns);
    gradient_map << gradient_state_, gradient_reference_;
    Eigen::MatrixXd offset_map = Eigen::MatrixXd::Zero(velocity_state_.rows(), columns);
    offset_map.leftCols(state_columns) = velocity_state_;
    const Eigen::VectorXd bound =
        Eigen::VectorXd::Constant(velocity_state_.rows(), max_velocity_mps_);
    active_set_ = std::make_unique<SplitCondensedQp>(hessian_, velocity_input_, gradient_map,
                                                     offset_map, -bound, bound, options);
    parameters_ = Eigen::VectorXd::Zero(columns);
  } else {
    ocp::QpSolverOptions options;
    options.max_iterations = settings.qp_max_iterations;
    options.tolerance = settings.qp_tolerance;
    solver_->setup(qp_.dims, options);
  }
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
  velocity_state_.resize(kNu * n, kNx);
  velocity_input_.resize(kNu * n, stacked_u);
  for (int k = 1; k <= n; ++k) {
    for (int j = 0; j < kNu; ++j) {
      const int row = (k - 1) * kNu + j;
      velocity_state_.row(row) = sx.row(k * kNx + kBoundedVelocities[j]);
      velocity_input_.row(row) = su.row(k * kNx + kBoundedVelocities[j]);
    }
  }
  references_ = Eigen::VectorXd::Zero(slots);
  inputs_ = Eigen::VectorXd::Zero(stacked_u);
  velocities_ = Eigen::VectorXd::Zero(kNu * n);
}

void LmpcQp::set_reference(int stage, const LinearState& reference) noexcept {
  const LinearStateMatrix& weight = stage < qp_.dims.horizon ? stage_weight_ : terminal_weight_;
  qp_.q[stage].head<kLinearStateSize>().noalias() = -weight * reference;
  for (int i = 0; i < kLinearStateSize; ++i) {
    const int slot = reference_slot_[stage * kLinearStateSize + i];
    if (slot >= 0) references_(slot) = reference(i);
  }
}

bool LmpcQp::solve_unconstrained() noexcept {
  inputs_.noalias() = gain_state_ * qp_.initial_state;
  inputs_.noalias() += gain_reference_ * references_;
  velocities_.noalias() = velocity_state_ * qp_.initial_state;
  velocities_.noalias() += velocity_input_ * inputs_;
  if (!inputs_.allFinite() || velocities_.cwiseAbs().maxCoeff() > max_velocity_mps_) return false;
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
    // Row (k - 1) 4 + j bounds speed j at stage k; next tick's stage k is this tick's k + 1.
    if (warm_start_) active_set_->shift_working_sets(kNu);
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
  return largest;
}

int LmpcQp::active_bound_count() const noexcept {
  if (active_set_) return active_set_->active_count();
  if (last_unconstrained_) return 0;
  int count = 0;
  for (int k = 0; k <= qp_.dims.horizon; ++k) {
    count += static_cast<int>((solution_.lam_x_upper[k].array() > kIpmActiveMultiplier).count());
    count += static_cast<int>((solution_.lam_x_lower[k].array() > kIpmActiveMultiplier).count());
  }
  return count;
}

ocp::QpSolveReport LmpcQp::solve(const LinearState& state,
                                 const VirtualInput& previous_input) noexcept {
  qp_.initial_state.head<kLinearStateSize>() = state;
  qp_.initial_state.tail<kNu>() = previous_input;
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
  return qp_.initial_state.tail<kNu>() + inputs_.head<kNu>();
}

}  // namespace furrow::lmpc
