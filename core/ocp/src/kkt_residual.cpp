// The KKT residual every QP backend is held against, and the data checks every backend makes.

#include <algorithm>
#include <cmath>

#include "furrow/ocp/qp_solver.hpp"
#include "qp_solve_inputs.hpp"

namespace furrow::ocp {
namespace {

/// Max that keeps NaN once seen, so a NaN anywhere makes the residual NaN.
void raise(double& worst, double value) noexcept {
  if (std::isnan(worst)) return;
  if (!(value <= worst)) worst = value;
}

/// Contribution of one box-bounded block z with multipliers lam_lower/lam_upper; `enforced`
/// false treats both bounds as absent (x_0 when it is fixed).
void add_bound_terms(const Eigen::VectorXd& z, const Eigen::VectorXd& lower,
                     const Eigen::VectorXd& upper, const Eigen::VectorXd& lam_lower,
                     const Eigen::VectorXd& lam_upper, bool enforced, KktResiduals& out) noexcept {
  for (Eigen::Index i = 0; i < z.size(); ++i) {
    const bool has_lower = enforced && std::isfinite(lower[i]);
    const bool has_upper = enforced && std::isfinite(upper[i]);
    if (enforced) {
      raise(out.bounds, lower[i] - z[i]);
      raise(out.bounds, z[i] - upper[i]);
    }
    raise(out.complementarity,
          has_lower ? std::abs(lam_lower[i] * (z[i] - lower[i])) : std::abs(lam_lower[i]));
    raise(out.complementarity,
          has_upper ? std::abs(lam_upper[i] * (upper[i] - z[i])) : std::abs(lam_upper[i]));
    raise(out.dual_sign, -lam_lower[i]);
    raise(out.dual_sign, -lam_upper[i]);
  }
}

// x * 0 is NaN exactly when x is infinite or NaN; the sum vectorises, where allFinite()
// compares coefficient by coefficient (a third of a warm-started NMPC QP solve).
bool finite(const Eigen::MatrixXd& m) noexcept {
  return (m.array() * 0.0).sum() == 0.0;
}
bool finite(const Eigen::VectorXd& v) noexcept {
  return (v.array() * 0.0).sum() == 0.0;
}

/// Row i of the column-major rows x cols matrix m times v (m(i, :) . v).
double row_dot(const Eigen::MatrixXd& m, Eigen::Index i, const Eigen::VectorXd& v) noexcept {
  const double* a = m.data() + i;
  const Eigen::Index rows = m.rows();
  double sum = 0.0;
  for (Eigen::Index j = 0; j < v.size(); ++j) sum += a[j * rows] * v[j];
  return sum;
}

/// y[0, rows) += m v for the column-major m: the inner loop runs down a column, which the
/// compiler vectorises (a row-wise dot product strides through memory).
void add_product(const Eigen::MatrixXd& m, const Eigen::VectorXd& v, double* y) noexcept {
  const Eigen::Index rows = m.rows();
  for (Eigen::Index j = 0; j < m.cols(); ++j) {
    const double* column = m.data() + j * rows;
    const double vj = v[j];
    for (Eigen::Index i = 0; i < rows; ++i) y[i] += column[i] * vj;
  }
}

// Stages up to this size take the column-wise products into stack buffers; larger ones the
// row-wise dot products, which need no buffer.
constexpr Eigen::Index kBufferedSize = 64;

/// Column i of m times v (m(:, i) . v).
double col_dot(const Eigen::MatrixXd& m, Eigen::Index i, const Eigen::VectorXd& v) noexcept {
  const double* a = m.data() + i * m.rows();
  double sum = 0.0;
  for (Eigen::Index j = 0; j < v.size(); ++j) sum += a[j] * v[j];
  return sum;
}

template <typename Blocks>
bool all_finite(const Blocks& blocks) noexcept {
  for (const auto& block : blocks) {
    if (!finite(block)) return false;
  }
  return true;
}

bool any_nan(const std::vector<Eigen::VectorXd>& blocks) noexcept {
  bool nan = false;
  for (const auto& block : blocks) {
    for (Eigen::Index i = 0; i < block.size(); ++i) nan = nan || std::isnan(block[i]);
  }
  return nan;
}

/// lower > upper, or a bound that excludes every real number.
bool inconsistent(const std::vector<Eigen::VectorXd>& lower,
                  const std::vector<Eigen::VectorXd>& upper, std::size_t first) noexcept {
  for (std::size_t k = first; k < lower.size(); ++k) {
    for (Eigen::Index i = 0; i < lower[k].size(); ++i) {
      const double l = lower[k][i];
      const double u = upper[k][i];
      if (l > u || l == kInfinity || u == -kInfinity) return true;
    }
  }
  return false;
}

}  // namespace

double KktResiduals::max() const noexcept {
  double worst = stationarity;
  raise(worst, dynamics);
  raise(worst, bounds);
  raise(worst, complementarity);
  raise(worst, dual_sign);
  return worst;
}

KktResiduals kkt_residuals(const OcpQp& qp, const OcpQpSolution& s) noexcept {
  KktResiduals out;
  const OcpQpDimensions& d = qp.dims;
  if (!has_dimensions(qp, d) || !has_dimensions(s, d)) {
    out.stationarity = kInfinity;
    return out;
  }
  const int n = d.horizon;
  const bool buffered = d.nx <= kBufferedSize && d.nu <= kBufferedSize;
  double qx[kBufferedSize], sx[kBufferedSize], ru[kBufferedSize], ax[kBufferedSize];
  for (int k = 0; k <= n; ++k) {
    const bool fixed_x0 = (k == 0 && qp.initial_state_fixed);
    if (buffered) {
      std::fill(qx, qx + d.nx, 0.0);
      add_product(qp.Q[k], s.x[k], qx);
      if (k < n) {
        std::fill(sx, sx + d.nu, 0.0);
        add_product(qp.S[k], s.x[k], sx);
        std::fill(ru, ru + d.nu, 0.0);
        add_product(qp.R[k], s.u[k], ru);
        std::fill(ax, ax + d.nx, 0.0);
        add_product(qp.A[k], s.x[k], ax);
        add_product(qp.B[k], s.u[k], ax);
      }
    }
    for (int i = 0; i < d.nx; ++i) {
      double g = (buffered ? qx[i] : row_dot(qp.Q[k], i, s.x[k])) + qp.q[k][i];
      if (k < n) g += col_dot(qp.S[k], i, s.u[k]) + col_dot(qp.A[k], i, s.pi[k]);
      if (k > 0) g -= s.pi[k - 1][i];
      if (fixed_x0) {
        g -= s.lam_initial[i];
      } else {
        g += s.lam_x_upper[k][i] - s.lam_x_lower[k][i];
        if (k == 0) raise(out.complementarity, std::abs(s.lam_initial[i]));
      }
      raise(out.stationarity, std::abs(g));
      if (fixed_x0) raise(out.dynamics, std::abs(s.x[0][i] - qp.initial_state[i]));
    }
    add_bound_terms(s.x[k], qp.x_lower[k], qp.x_upper[k], s.lam_x_lower[k], s.lam_x_upper[k],
                    !fixed_x0, out);
    if (k == n) break;
    for (int i = 0; i < d.nu; ++i) {
      const double products =
          buffered ? sx[i] + ru[i] : row_dot(qp.S[k], i, s.x[k]) + row_dot(qp.R[k], i, s.u[k]);
      const double g = products + qp.r[k][i] + col_dot(qp.B[k], i, s.pi[k]) + s.lam_u_upper[k][i] -
                       s.lam_u_lower[k][i];
      raise(out.stationarity, std::abs(g));
    }
    for (int i = 0; i < d.nx; ++i) {
      const double products =
          buffered ? ax[i] : row_dot(qp.A[k], i, s.x[k]) + row_dot(qp.B[k], i, s.u[k]);
      const double c = products + qp.b[k][i] - s.x[k + 1][i];
      raise(out.dynamics, std::abs(c));
    }
    add_bound_terms(s.u[k], qp.u_lower[k], qp.u_upper[k], s.lam_u_lower[k], s.lam_u_upper[k], true,
                    out);
  }
  return out;
}

double kkt_residual(const OcpQp& qp, const OcpQpSolution& solution) noexcept {
  return kkt_residuals(qp, solution).max();
}

QpDataCheck check_qp_data(const OcpQp& qp, const OcpQpDimensions& dimensions) noexcept {
  if (!has_dimensions(qp, dimensions)) {
    return {QpStatus::invalid_input, kQpSizesMessage};
  }
  if (!all_finite(qp.A) || !all_finite(qp.B) || !all_finite(qp.b) || !all_finite(qp.Q) ||
      !all_finite(qp.S) || !all_finite(qp.R) || !all_finite(qp.q) || !all_finite(qp.r) ||
      !qp.initial_state.allFinite()) {
    return {QpStatus::non_finite, kNonFiniteDataMessage};
  }
  if (any_nan(qp.x_lower) || any_nan(qp.x_upper) || any_nan(qp.u_lower) || any_nan(qp.u_upper)) {
    return {QpStatus::non_finite, kNanBoundMessage};
  }
  const std::size_t first_state = qp.initial_state_fixed ? 1 : 0;
  if (inconsistent(qp.x_lower, qp.x_upper, first_state) ||
      inconsistent(qp.u_lower, qp.u_upper, 0)) {
    return {QpStatus::infeasible, kInconsistentBoundsMessage};
  }
  return {};
}

}  // namespace furrow::ocp
