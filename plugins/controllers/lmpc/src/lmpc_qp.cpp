#include "furrow/lmpc/lmpc_qp.hpp"

#include <Eigen/Cholesky>
#include <stdexcept>

namespace furrow::lmpc {

namespace {
constexpr int kNx = kAugmentedStateSize;
constexpr int kNu = kVirtualInputSize;
constexpr int kBoundedVelocities[] = {z::vxt, z::vyt, z::vxi, z::vyi};
}  // namespace

LmpcQp::LmpcQp(const DiscreteLinearModel& model, int horizon, const LmpcSettings& settings)
    : qp_(ocp::OcpQpDimensions{horizon, kNx, kNu}),
      solution_(ocp::OcpQpDimensions{horizon, kNx, kNu}),
      solver_(ocp::make_qp_solver(settings.qp_solver)) {
  if (!solver_)
    throw std::invalid_argument("qp_solver: unknown solver '" + settings.qp_solver + "'");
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
  max_velocity_mps_ = settings.max_velocity_mps;
  condense(settings);

  ocp::QpSolverOptions options;
  options.max_iterations = settings.qp_max_iterations;
  options.tolerance = settings.qp_tolerance;
  solver_->setup(qp_.dims, options);
}

void LmpcQp::condense(const LmpcSettings& settings) {
  (void)settings;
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
  Eigen::MatrixXd weight = Eigen::MatrixXd::Zero(stacked_x, stacked_x);
  Eigen::MatrixXd embed = Eigen::MatrixXd::Zero(stacked_x, kLinearStateSize * (n + 1));
  for (int k = 0; k <= n; ++k) {
    weight.block(k * kNx, k * kNx, kNx, kNx) = qp_.Q[k];
    embed.block(k * kNx, k * kLinearStateSize, kLinearStateSize, kLinearStateSize).setIdentity();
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
  references_ = Eigen::VectorXd::Zero(kLinearStateSize * (n + 1));
  inputs_ = Eigen::VectorXd::Zero(stacked_u);
  velocities_ = Eigen::VectorXd::Zero(kNu * n);
}

void LmpcQp::set_reference(int stage, const LinearState& reference) noexcept {
  const LinearStateMatrix& weight = stage < qp_.dims.horizon ? stage_weight_ : terminal_weight_;
  qp_.q[stage].head<kLinearStateSize>().noalias() = -weight * reference;
  references_.segment<kLinearStateSize>(stage * kLinearStateSize) = reference;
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

ocp::QpSolveReport LmpcQp::solve(const LinearState& state,
                                 const VirtualInput& previous_input) noexcept {
  qp_.initial_state.head<kLinearStateSize>() = state;
  qp_.initial_state.tail<kNu>() = previous_input;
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
  return solver_->solve(qp_, solution_);
}

VirtualInput LmpcQp::first_input() const noexcept {
  return qp_.initial_state.tail<kNu>() + solution_.u[0];
}

}  // namespace furrow::lmpc
