#include "furrow/ocp/mhe_augmented_dynamics.hpp"

#include <stdexcept>
#include <string>

namespace furrow::ocp {

MheAugmentedDynamics::MheAugmentedDynamics(DiscreteDynamics& inner,
                                           std::vector<ParameterRole> roles)
    : inner_(inner), nx_(inner.state_size()), nu_(inner.input_size()), np_(inner.parameter_size()) {
  if (!inner.computes_parameter_sensitivity()) {
    throw std::invalid_argument(
        "MheAugmentedDynamics: the inner model must compute its parameter sensitivity");
  }
  if (static_cast<int>(roles.size()) != np_) {
    throw std::invalid_argument("MheAugmentedDynamics: " + std::to_string(roles.size()) +
                                " parameter roles for a model with " + std::to_string(np_) +
                                " parameters");
  }
  for (int i = 0; i < np_; ++i) {
    (roles[i] == ParameterRole::constant ? constant_ : per_interval_).push_back(i);
  }
  parameters_ = Eigen::VectorXd::Zero(np_);
  x_next_ = Eigen::VectorXd::Zero(nx_);
  inner_A_ = Eigen::MatrixXd::Zero(nx_, nx_);
  inner_B_ = Eigen::MatrixXd::Zero(nx_, nu_);
  inner_P_ = Eigen::MatrixXd::Zero(nx_, np_);
}

void MheAugmentedDynamics::gather_parameters(const Eigen::Ref<const Eigen::VectorXd>& z,
                                             const Eigen::Ref<const Eigen::VectorXd>& w,
                                             Eigen::Ref<Eigen::VectorXd> p) const noexcept {
  for (std::size_t i = 0; i < constant_.size(); ++i) p(constant_[i]) = z(nx_ + i);
  for (std::size_t i = 0; i < per_interval_.size(); ++i) p(per_interval_[i]) = w(nu_ + i);
}

void MheAugmentedDynamics::simulate(const Eigen::Ref<const Eigen::VectorXd>& z,
                                    const Eigen::Ref<const Eigen::VectorXd>& w,
                                    const Eigen::Ref<const Eigen::VectorXd>& /*p*/,
                                    Eigen::Ref<Eigen::VectorXd> z_next) noexcept {
  gather_parameters(z, w, parameters_);
  inner_.simulate(z.head(nx_), w.head(nu_), parameters_, x_next_);
  z_next.head(nx_) = x_next_;
  z_next.tail(z.size() - nx_) = z.tail(z.size() - nx_);
}

void MheAugmentedDynamics::linearize(const Eigen::Ref<const Eigen::VectorXd>& z,
                                     const Eigen::Ref<const Eigen::VectorXd>& w,
                                     const Eigen::Ref<const Eigen::VectorXd>& /*p*/,
                                     Eigen::Ref<Eigen::VectorXd> z_next,
                                     Eigen::Ref<Eigen::MatrixXd> A, Eigen::Ref<Eigen::MatrixXd> B,
                                     Eigen::Ref<Eigen::MatrixXd> /*P*/) noexcept {
  gather_parameters(z, w, parameters_);
  inner_.linearize(z.head(nx_), w.head(nu_), parameters_, x_next_, inner_A_, inner_B_, inner_P_);
  const int nc = static_cast<int>(constant_.size());
  z_next.head(nx_) = x_next_;
  z_next.tail(nc) = z.tail(nc);
  A.setZero();
  B.setZero();
  A.topLeftCorner(nx_, nx_) = inner_A_;
  B.topLeftCorner(nx_, nu_) = inner_B_;
  for (int i = 0; i < nc; ++i) {
    A.col(nx_ + i).head(nx_) = inner_P_.col(constant_[i]);
    A(nx_ + i, nx_ + i) = 1.0;
  }
  for (std::size_t i = 0; i < per_interval_.size(); ++i) {
    B.col(nu_ + i).head(nx_) = inner_P_.col(per_interval_[i]);
  }
}

}  // namespace furrow::ocp
