#include "furrow/ocp/mhe_augmented_dynamics.hpp"

#include <stdexcept>
#include <string>

namespace furrow::ocp {

MheAugmentedDynamics::MheAugmentedDynamics(DiscreteDynamics& inner,
                                           std::vector<ParameterRole> roles)
    : AugmentedDynamics(inner) {
  if (!inner.computes_parameter_sensitivity()) {
    throw std::invalid_argument(
        "MheAugmentedDynamics: the inner model must compute its parameter sensitivity");
  }
  const int np = inner.parameter_size();
  if (static_cast<int>(roles.size()) != np) {
    throw std::invalid_argument("MheAugmentedDynamics: " + std::to_string(roles.size()) +
                                " parameter roles for a model with " + std::to_string(np) +
                                " parameters");
  }
  for (int i = 0; i < np; ++i) {
    if (roles[i] == ParameterRole::constant) constant_.push_back(i);
    if (roles[i] == ParameterRole::per_interval) per_interval_.push_back(i);
  }
}

void MheAugmentedDynamics::gather_parameters(const Eigen::Ref<const Eigen::VectorXd>& z,
                                             const Eigen::Ref<const Eigen::VectorXd>& w,
                                             Eigen::Ref<Eigen::VectorXd> p) const noexcept {
  const int nx = model_state_size();
  const int nu = model_input_size();
  p.setZero();  // Unused parameters.
  for (std::size_t i = 0; i < constant_.size(); ++i) p(constant_[i]) = z(nx + i);
  for (std::size_t i = 0; i < per_interval_.size(); ++i) p(per_interval_[i]) = w(nu + i);
}

void MheAugmentedDynamics::inner_arguments(
    const Eigen::Ref<const Eigen::VectorXd>& z, const Eigen::Ref<const Eigen::VectorXd>& w,
    const Eigen::Ref<const Eigen::VectorXd>& /*p*/, Eigen::Ref<Eigen::VectorXd> inner_input,
    Eigen::Ref<Eigen::VectorXd> inner_parameters) const noexcept {
  inner_input = w.head(model_input_size());
  gather_parameters(z, w, inner_parameters);
}

void MheAugmentedDynamics::next_extra_states(const Eigen::Ref<const Eigen::VectorXd>& z,
                                             const Eigen::Ref<const Eigen::VectorXd>& /*input*/,
                                             Eigen::Ref<Eigen::VectorXd> z_next) const noexcept {
  // Window-constant parameters: p_{k+1} = p_k.
  const int nc = static_cast<int>(constant_.size());
  z_next.tail(nc) = z.tail(nc);
}

void MheAugmentedDynamics::assemble(const Eigen::MatrixXd& inner_A, const Eigen::MatrixXd& inner_B,
                                    const Eigen::MatrixXd& inner_P, Eigen::Ref<Eigen::MatrixXd> A,
                                    Eigen::Ref<Eigen::MatrixXd> B,
                                    Eigen::Ref<Eigen::MatrixXd> /*P*/) const noexcept {
  // Every entry written once: z_next = (F(x, u, p), p_constant).
  const int nx = model_state_size();
  const int nu = model_input_size();
  const int nc = static_cast<int>(constant_.size());
  const int nq = static_cast<int>(per_interval_.size());
  A.topLeftCorner(nx, nx) = inner_A;
  for (int i = 0; i < nc; ++i) A.col(nx + i).head(nx) = inner_P.col(constant_[i]);
  A.bottomLeftCorner(nc, nx).setZero();
  A.bottomRightCorner(nc, nc).setIdentity();
  B.topLeftCorner(nx, nu) = inner_B;
  for (int i = 0; i < nq; ++i) B.col(nu + i).head(nx) = inner_P.col(per_interval_[i]);
  B.bottomRows(nc).setZero();
}

}  // namespace furrow::ocp
