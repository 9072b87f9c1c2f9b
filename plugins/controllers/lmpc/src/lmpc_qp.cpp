#include "furrow/lmpc/lmpc_qp.hpp"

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

  ocp::QpSolverOptions options;
  options.max_iterations = settings.qp_max_iterations;
  options.tolerance = settings.qp_tolerance;
  solver_->setup(qp_.dims, options);
}

void LmpcQp::set_reference(int stage, const LinearState& reference) noexcept {
  const LinearStateMatrix& weight = stage < qp_.dims.horizon ? stage_weight_ : terminal_weight_;
  qp_.q[stage].head<kLinearStateSize>().noalias() = -weight * reference;
}

ocp::QpSolveReport LmpcQp::solve(const LinearState& state,
                                 const VirtualInput& previous_input) noexcept {
  qp_.initial_state.head<kLinearStateSize>() = state;
  qp_.initial_state.tail<kNu>() = previous_input;
  return solver_->solve(qp_, solution_);
}

VirtualInput LmpcQp::first_input() const noexcept {
  return qp_.initial_state.tail<kNu>() + solution_.u[0];
}

}  // namespace furrow::lmpc
