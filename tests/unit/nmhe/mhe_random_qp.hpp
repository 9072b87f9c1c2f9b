#pragma once
// Random QPs of the NMHE's shape for the tests of the MHE recursion (MheRecursiveQp).
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <random>

#include "furrow/ocp/ocp_qp.hpp"

namespace furrow::ocp::testing {

inline constexpr int kModelStates = 7;  // The rest of z are window-constant parameters.

/// An MHE QP in deltas: N intervals, nz states of which nz - 7 are constant parameters,
/// outputs on 5 model states (weights ~1e3, as the paper's GNSS), diagonal input costs.
inline OcpQp random_mhe_qp(int horizon, int nz, int nw, unsigned seed) {
  std::mt19937_64 random(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  OcpQp qp(OcpQpDimensions{horizon, nz, nw});
  qp.initial_state_fixed = false;
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(5, nz);
  for (int r = 0; r < 5; ++r) C(r, r) = 1.0;
  for (int k = 0; k < horizon; ++k) {
    Eigen::MatrixXd& A = qp.A[k];
    A = Eigen::MatrixXd::Identity(nz, nz);
    A.topRows(kModelStates) +=
        0.05 * Eigen::MatrixXd::NullaryExpr(kModelStates, nz, [&] { return normal(random); });
    qp.B[k].setZero();
    qp.B[k].topRows(kModelStates) =
        0.1 * Eigen::MatrixXd::NullaryExpr(kModelStates, nw, [&] { return normal(random); });
    qp.b[k].setZero();
    qp.b[k].head(kModelStates) =
        0.01 * Eigen::VectorXd::NullaryExpr(kModelStates, [&] { return normal(random); });
    qp.S[k].setZero();
    qp.R[k] = (2e3 * Eigen::VectorXd::Constant(nw, 1.0) +
               1e3 * Eigen::VectorXd::NullaryExpr(nw, [&] {
                 return std::abs(normal(random));
               })).asDiagonal();
    qp.r[k] = 10.0 * Eigen::VectorXd::NullaryExpr(nw, [&] { return normal(random); });
  }
  for (int k = 0; k <= horizon; ++k) {
    qp.Q[k] = 2.2e3 * C.transpose() * C;
    qp.q[k] =
        50.0 * C.transpose() * Eigen::VectorXd::NullaryExpr(5, [&] { return normal(random); });
    qp.x_lower[k].setConstant(-kInfinity);
    qp.x_upper[k].setConstant(kInfinity);
  }
  for (int k = 0; k < horizon; ++k) {
    qp.u_lower[k].setConstant(-kInfinity);
    qp.u_upper[k].setConstant(kInfinity);
  }
  // Arrival cost: D_update-like diagonal weights on node 0.
  qp.Q[0].diagonal().array() += 2.0 * 0.25;
  qp.q[0] += Eigen::VectorXd::NullaryExpr(nz, [&] { return normal(random); });
  return qp;
}

inline double worst_gap(const OcpQpSolution& a, const OcpQpSolution& b) {
  double gap = 0.0;
  for (std::size_t k = 0; k < a.x.size(); ++k) gap = std::max(gap, (a.x[k] - b.x[k]).norm());
  for (std::size_t k = 0; k < a.u.size(); ++k) gap = std::max(gap, (a.u[k] - b.u[k]).norm());
  return gap;
}

/// Bounds every parameter state at all nodes so that the unconstrained step crosses the first
/// two (one from above, one from below) and stays clear of the rest.
inline void bound_parameters_across(OcpQp& qp, const OcpQpSolution& unconstrained) {
  const int N = qp.dims.horizon;
  for (int i = kModelStates; i < qp.dims.nx; ++i) {
    const double value = unconstrained.x[N](i);
    const double lower = i == kModelStates + 1 ? value + 0.05 : value - 10.0;
    const double upper = i == kModelStates ? value - 0.05 : value + 10.0;
    for (int k = 0; k <= N; ++k) {
      qp.x_lower[k](i) = lower;
      qp.x_upper[k](i) = upper;
    }
  }
}

}  // namespace furrow::ocp::testing
