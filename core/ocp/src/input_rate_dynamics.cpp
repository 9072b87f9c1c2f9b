#include "furrow/ocp/input_rate_dynamics.hpp"

namespace furrow::ocp {

void InputRateDynamics::inner_arguments(
    const Eigen::Ref<const Eigen::VectorXd>& z, const Eigen::Ref<const Eigen::VectorXd>& du,
    const Eigen::Ref<const Eigen::VectorXd>& p, Eigen::Ref<Eigen::VectorXd> inner_input,
    Eigen::Ref<Eigen::VectorXd> inner_parameters) const noexcept {
  inner_input = z.tail(model_input_size()) + du;
  inner_parameters = p;
}

void InputRateDynamics::next_extra_states(const Eigen::Ref<const Eigen::VectorXd>& /*z*/,
                                          const Eigen::Ref<const Eigen::VectorXd>& inner_input,
                                          Eigen::Ref<Eigen::VectorXd> z_next) const noexcept {
  z_next.tail(model_input_size()) = inner_input;
}

void InputRateDynamics::assemble(const Eigen::MatrixXd& inner_A, const Eigen::MatrixXd& inner_B,
                                 const Eigen::MatrixXd& inner_P, Eigen::Ref<Eigen::MatrixXd> A,
                                 Eigen::Ref<Eigen::MatrixXd> B,
                                 Eigen::Ref<Eigen::MatrixXd> P) const noexcept {
  const int nx = model_state_size();
  const int nu = model_input_size();
  // dz_next/dz = [[A, B], [0, I]], dz_next/ddu = [[B], [I]], dz_next/dp = [[P], [0]].
  A.topLeftCorner(nx, nx) = inner_A;
  A.topRightCorner(nx, nu) = inner_B;
  A.bottomLeftCorner(nu, nx).setZero();
  A.bottomRightCorner(nu, nu).setIdentity();
  B.topRows(nx) = inner_B;
  B.bottomRows(nu).setIdentity();
  if (inner().computes_parameter_sensitivity()) {
    P.topRows(nx) = inner_P;
    P.bottomRows(nu).setZero();
  }
}

}  // namespace furrow::ocp
