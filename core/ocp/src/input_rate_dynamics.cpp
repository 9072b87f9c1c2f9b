#include "furrow/ocp/input_rate_dynamics.hpp"

namespace furrow::ocp {

InputRateDynamics::InputRateDynamics(DiscreteDynamics& inner)
    : inner_(inner),
      nx_(inner.state_size()),
      nu_(inner.input_size()),
      applied_input_(Eigen::VectorXd::Zero(nu_)),
      x_next_(Eigen::VectorXd::Zero(nx_)),
      inner_A_(Eigen::MatrixXd::Zero(nx_, nx_)),
      inner_B_(Eigen::MatrixXd::Zero(nx_, nu_)),
      inner_P_(Eigen::MatrixXd::Zero(
          inner.computes_parameter_sensitivity() ? nx_ : 0,
          inner.computes_parameter_sensitivity() ? inner.parameter_size() : 0)) {}

void InputRateDynamics::simulate(const Eigen::Ref<const Eigen::VectorXd>& z,
                                 const Eigen::Ref<const Eigen::VectorXd>& du,
                                 const Eigen::Ref<const Eigen::VectorXd>& p,
                                 Eigen::Ref<Eigen::VectorXd> z_next) noexcept {
  applied_input_ = z.tail(nu_) + du;
  inner_.simulate(z.head(nx_), applied_input_, p, x_next_);
  z_next.head(nx_) = x_next_;
  z_next.tail(nu_) = applied_input_;
}

void InputRateDynamics::linearize(const Eigen::Ref<const Eigen::VectorXd>& z,
                                  const Eigen::Ref<const Eigen::VectorXd>& du,
                                  const Eigen::Ref<const Eigen::VectorXd>& p,
                                  Eigen::Ref<Eigen::VectorXd> z_next, Eigen::Ref<Eigen::MatrixXd> A,
                                  Eigen::Ref<Eigen::MatrixXd> B,
                                  Eigen::Ref<Eigen::MatrixXd> P) noexcept {
  applied_input_ = z.tail(nu_) + du;
  inner_.linearize(z.head(nx_), applied_input_, p, x_next_, inner_A_, inner_B_, inner_P_);
  z_next.head(nx_) = x_next_;
  z_next.tail(nu_) = applied_input_;
  // dz_next/dz = [[A, B], [0, I]], dz_next/ddu = [[B], [I]], dz_next/dp = [[P], [0]].
  A.setZero();
  A.topLeftCorner(nx_, nx_) = inner_A_;
  A.topRightCorner(nx_, nu_) = inner_B_;
  A.bottomRightCorner(nu_, nu_).setIdentity();
  B.topRows(nx_) = inner_B_;
  B.bottomRows(nu_).setIdentity();
  if (inner_.computes_parameter_sensitivity()) {
    P.topRows(nx_) = inner_P_;
    P.bottomRows(nu_).setZero();
  }
}

}  // namespace furrow::ocp
