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
