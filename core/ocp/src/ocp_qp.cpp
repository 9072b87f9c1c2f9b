#include "furrow/ocp/ocp_qp.hpp"

namespace furrow::ocp {

OcpQp::OcpQp(const OcpQpDimensions& d)
    : dims(d),
      A(d.horizon, Eigen::MatrixXd::Zero(d.nx, d.nx)),
      B(d.horizon, Eigen::MatrixXd::Zero(d.nx, d.nu)),
      b(d.horizon, Eigen::VectorXd::Zero(d.nx)),
      Q(d.horizon + 1, Eigen::MatrixXd::Zero(d.nx, d.nx)),
      S(d.horizon, Eigen::MatrixXd::Zero(d.nu, d.nx)),
      R(d.horizon, Eigen::MatrixXd::Identity(d.nu, d.nu)),
      q(d.horizon + 1, Eigen::VectorXd::Zero(d.nx)),
      r(d.horizon, Eigen::VectorXd::Zero(d.nu)),
      x_lower(d.horizon + 1, Eigen::VectorXd::Constant(d.nx, -kInfinity)),
      x_upper(d.horizon + 1, Eigen::VectorXd::Constant(d.nx, kInfinity)),
      u_lower(d.horizon, Eigen::VectorXd::Constant(d.nu, -kInfinity)),
      u_upper(d.horizon, Eigen::VectorXd::Constant(d.nu, kInfinity)),
      initial_state(Eigen::VectorXd::Zero(d.nx)) {}

OcpQpSolution::OcpQpSolution(const OcpQpDimensions& d)
    : x(d.horizon + 1, Eigen::VectorXd::Zero(d.nx)),
      u(d.horizon, Eigen::VectorXd::Zero(d.nu)),
      pi(d.horizon, Eigen::VectorXd::Zero(d.nx)),
      lam_x_lower(d.horizon + 1, Eigen::VectorXd::Zero(d.nx)),
      lam_x_upper(d.horizon + 1, Eigen::VectorXd::Zero(d.nx)),
      lam_u_lower(d.horizon, Eigen::VectorXd::Zero(d.nu)),
      lam_u_upper(d.horizon, Eigen::VectorXd::Zero(d.nu)),
      lam_initial(Eigen::VectorXd::Zero(d.nx)) {}

}  // namespace furrow::ocp

namespace furrow::ocp {
namespace {

bool all_sized(const std::vector<Eigen::MatrixXd>& blocks, std::size_t count, Eigen::Index rows,
               Eigen::Index cols) {
  if (blocks.size() != count) return false;
  for (const auto& block : blocks) {
    if (block.rows() != rows || block.cols() != cols) return false;
  }
  return true;
}

bool all_sized(const std::vector<Eigen::VectorXd>& blocks, std::size_t count, Eigen::Index size) {
  if (blocks.size() != count) return false;
  for (const auto& block : blocks) {
    if (block.size() != size) return false;
  }
  return true;
}

/// v' M w without temporaries.
double bilinear(const Eigen::VectorXd& v, const Eigen::MatrixXd& m, const Eigen::VectorXd& w) {
  double sum = 0.0;
  for (Eigen::Index i = 0; i < m.rows(); ++i) sum += v[i] * m.row(i).dot(w);
  return sum;
}

}  // namespace

bool has_dimensions(const OcpQp& qp, const OcpQpDimensions& d) noexcept {
  if (d.horizon < 1 || d.nx < 1 || d.nu < 0 || !(qp.dims == d)) return false;
  const auto n = static_cast<std::size_t>(d.horizon);
  return all_sized(qp.A, n, d.nx, d.nx) && all_sized(qp.B, n, d.nx, d.nu) &&
         all_sized(qp.b, n, d.nx) && all_sized(qp.Q, n + 1, d.nx, d.nx) &&
         all_sized(qp.S, n, d.nu, d.nx) && all_sized(qp.R, n, d.nu, d.nu) &&
         all_sized(qp.q, n + 1, d.nx) && all_sized(qp.r, n, d.nu) &&
         all_sized(qp.x_lower, n + 1, d.nx) && all_sized(qp.x_upper, n + 1, d.nx) &&
         all_sized(qp.u_lower, n, d.nu) && all_sized(qp.u_upper, n, d.nu) &&
         qp.initial_state.size() == d.nx;
}

bool has_dimensions(const OcpQpSolution& s, const OcpQpDimensions& d) noexcept {
  if (d.horizon < 1 || d.nx < 1 || d.nu < 0) return false;
  const auto n = static_cast<std::size_t>(d.horizon);
  return all_sized(s.x, n + 1, d.nx) && all_sized(s.u, n, d.nu) && all_sized(s.pi, n, d.nx) &&
         all_sized(s.lam_x_lower, n + 1, d.nx) && all_sized(s.lam_x_upper, n + 1, d.nx) &&
         all_sized(s.lam_u_lower, n, d.nu) && all_sized(s.lam_u_upper, n, d.nu) &&
         s.lam_initial.size() == d.nx;
}

double qp_objective(const OcpQp& qp, const OcpQpSolution& s) noexcept {
  const int n = qp.dims.horizon;
  double cost = 0.0;
  for (int k = 0; k < n; ++k) {
    cost += 0.5 * bilinear(s.x[k], qp.Q[k], s.x[k]) + bilinear(s.u[k], qp.S[k], s.x[k]) +
            0.5 * bilinear(s.u[k], qp.R[k], s.u[k]) + qp.q[k].dot(s.x[k]) + qp.r[k].dot(s.u[k]);
  }
  cost += 0.5 * bilinear(s.x[n], qp.Q[n], s.x[n]) + qp.q[n].dot(s.x[n]);
  return cost;
}

}  // namespace furrow::ocp
