#include "furrow/ocp/augmented_dynamics.hpp"

namespace furrow::ocp {

AugmentedDynamics::AugmentedDynamics(DiscreteDynamics& inner)
    : inner_(inner),
      nx_(inner.state_size()),
      nu_(inner.input_size()),
      inner_input_(Eigen::VectorXd::Zero(nu_)),
      inner_parameters_(Eigen::VectorXd::Zero(inner.parameter_size())),
      x_next_(Eigen::VectorXd::Zero(nx_)),
      inner_A_(Eigen::MatrixXd::Zero(nx_, nx_)),
      inner_B_(Eigen::MatrixXd::Zero(nx_, nu_)),
      inner_P_(Eigen::MatrixXd::Zero(
          inner.computes_parameter_sensitivity() ? nx_ : 0,
          inner.computes_parameter_sensitivity() ? inner.parameter_size() : 0)) {}

void AugmentedDynamics::simulate(const Eigen::Ref<const Eigen::VectorXd>& z,
                                 const Eigen::Ref<const Eigen::VectorXd>& w,
                                 const Eigen::Ref<const Eigen::VectorXd>& p,
                                 Eigen::Ref<Eigen::VectorXd> z_next) noexcept {
  inner_arguments(z, w, p, inner_input_, inner_parameters_);
  inner_.simulate(z.head(nx_), inner_input_, inner_parameters_, x_next_);
  z_next.head(nx_) = x_next_;
  next_extra_states(z, inner_input_, z_next);
}

void AugmentedDynamics::linearize(const Eigen::Ref<const Eigen::VectorXd>& z,
                                  const Eigen::Ref<const Eigen::VectorXd>& w,
                                  const Eigen::Ref<const Eigen::VectorXd>& p,
                                  Eigen::Ref<Eigen::VectorXd> z_next, Eigen::Ref<Eigen::MatrixXd> A,
                                  Eigen::Ref<Eigen::MatrixXd> B,
                                  Eigen::Ref<Eigen::MatrixXd> P) noexcept {
  inner_arguments(z, w, p, inner_input_, inner_parameters_);
  inner_.linearize(z.head(nx_), inner_input_, inner_parameters_, x_next_, inner_A_, inner_B_,
                   inner_P_);
  z_next.head(nx_) = x_next_;
  next_extra_states(z, inner_input_, z_next);
  assemble(inner_A_, inner_B_, inner_P_, A, B, P);
}

}  // namespace furrow::ocp
