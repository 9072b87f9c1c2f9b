#pragma once
// A dense reference for OcpQp in tests: stacks the whole stage-wise QP into one KKT system
//   [H E'; E 0] [w; y] = [-g; e]
// and solves it with a partially pivoted LU. It handles the equality constraints only; a
// solution that violates any box bound is reported as `infeasible`, so tests that use it keep
// every bound inactive (and say so). All memory is sized in setup().

#include <Eigen/Dense>
#include <algorithm>

#include "furrow/ocp/qp_solver.hpp"

namespace furrow::ocp::testing {

class DenseReferenceQpSolver final : public OcpQpSolver {
 public:
  std::string_view name() const noexcept override { return "dense_reference"; }

  void setup(const OcpQpDimensions& dimensions, const QpSolverOptions&) override {
    dims_ = dimensions;
    const int n = dims_.horizon;
    variables_ = (n + 1) * dims_.nx + n * dims_.nu;
    constraints_ = (n + 1) * dims_.nx;  // initial state (pinned or freed below) + N gaps
    const int size = variables_ + constraints_;
    kkt_ = Eigen::MatrixXd::Zero(size, size);
    rhs_ = Eigen::VectorXd::Zero(size);
    solution_ = Eigen::VectorXd::Zero(size);
    residual_ = Eigen::VectorXd::Zero(size);
    lu_ = Eigen::PartialPivLU<Eigen::MatrixXd>(size);
  }

  QpSolveReport solve(const OcpQp& qp, OcpQpSolution& out) noexcept override {
    QpSolveReport report;
    if (!(qp.dims == dims_)) {
      report.status = QpStatus::invalid_input;
      return report;
    }
    const int n = dims_.horizon;
    const int nx = dims_.nx;
    const int nu = dims_.nu;
    kkt_.setZero();
    rhs_.setZero();
    for (int k = 0; k <= n; ++k) {
      const int xo = x_offset(k);
      kkt_.block(xo, xo, nx, nx) = qp.Q[k];
      rhs_.segment(xo, nx) = -qp.q[k];
      if (k == n) break;
      const int uo = xo + nx;
      kkt_.block(uo, xo, nu, nx) = qp.S[k];
      kkt_.block(xo, uo, nx, nu) = qp.S[k].transpose();
      kkt_.block(uo, uo, nu, nu) = qp.R[k];
      rhs_.segment(uo, nu) = -qp.r[k];
      // Gap row block k+1: A x_k + B u_k - x_{k+1} = -b_k.
      const int row = variables_ + (k + 1) * nx;
      kkt_.block(row, xo, nx, nx) = qp.A[k];
      kkt_.block(row, uo, nx, nu) = qp.B[k];
      kkt_.block(row, x_offset(k + 1), nx, nx) = -Eigen::MatrixXd::Identity(nx, nx);
      rhs_.segment(row, nx) = -qp.b[k];
    }
    if (qp.initial_state_fixed) {
      kkt_.block(variables_, 0, nx, nx).setIdentity();
      rhs_.segment(variables_, nx) = qp.initial_state;
    } else {
      // No initial constraint: a -I block on its own multipliers keeps the system square.
      kkt_.block(variables_, variables_, nx, nx) = -Eigen::MatrixXd::Identity(nx, nx);
    }
    // Symmetric fill of the constraint Jacobian transpose.
    kkt_.topRightCorner(variables_, constraints_) =
        kkt_.bottomLeftCorner(constraints_, variables_).transpose();
    lu_.compute(kkt_);
    solution_.noalias() = lu_.solve(rhs_);
    if (!solution_.allFinite()) {
      report.status = QpStatus::numerical_error;
      return report;
    }
    double bound_violation = 0.0;
    for (int k = 0; k <= n; ++k) {
      out.x[k] = solution_.segment(x_offset(k), nx);
      bound_violation = std::max(bound_violation, (out.x[k] - qp.x_upper[k]).maxCoeff());
      bound_violation = std::max(bound_violation, (qp.x_lower[k] - out.x[k]).maxCoeff());
      if (k == n) break;
      out.u[k] = solution_.segment(x_offset(k) + nx, nu);
      bound_violation = std::max(bound_violation, (out.u[k] - qp.u_upper[k]).maxCoeff());
      bound_violation = std::max(bound_violation, (qp.u_lower[k] - out.u[k]).maxCoeff());
      out.pi[k] = solution_.segment(variables_ + (k + 1) * nx, nx);
      out.lam_u_lower[k].setZero();
      out.lam_u_upper[k].setZero();
    }
    for (int k = 0; k <= n; ++k) {
      out.lam_x_lower[k].setZero();
      out.lam_x_upper[k].setZero();
    }
    out.lam_initial = solution_.segment(variables_, nx);
    report.iterations = 1;
    residual_.noalias() = kkt_ * solution_;
    residual_ -= rhs_;
    report.kkt_residual = residual_.lpNorm<Eigen::Infinity>();
    report.objective = qp_objective(qp, out);
    if (bound_violation > 0.0) {
      report.status = QpStatus::infeasible;
      report.message = "dense reference: a box bound would be active";
      return report;
    }
    report.status = QpStatus::converged;
    report.solution_usable = true;
    return report;
  }

 private:
  int x_offset(int k) const { return k * (dims_.nx + dims_.nu); }

  OcpQpDimensions dims_{};
  int variables_ = 0;
  int constraints_ = 0;
  Eigen::MatrixXd kkt_;
  Eigen::VectorXd rhs_;
  Eigen::VectorXd solution_;
  Eigen::VectorXd residual_;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
};

}  // namespace furrow::ocp::testing
