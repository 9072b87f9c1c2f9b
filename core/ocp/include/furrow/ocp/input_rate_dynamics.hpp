#pragma once
// Turns a model with input u into one whose input is the change du, so that a least-squares
// cost can weight du (paper eq. 9) while the QP keeps plain box bounds:
//   z = (x, u_prev),  du input,  u = u_prev + du,
//   z_next = (F(x, u_prev + du, p), u_prev + du).
// Bounds on the applied input u_k become state bounds on the u_prev part of z_{k+1}.

#include <Eigen/Core>

#include "furrow/ocp/augmented_dynamics.hpp"

namespace furrow::ocp {

class InputRateDynamics final : public AugmentedDynamics {
 public:
  /// `inner` must outlive this object. Allocates its scratch memory here.
  explicit InputRateDynamics(DiscreteDynamics& inner) : AugmentedDynamics(inner) {}

  int state_size() const noexcept override { return model_state_size() + model_input_size(); }
  int input_size() const noexcept override { return model_input_size(); }
  int parameter_size() const noexcept override { return inner().parameter_size(); }
  bool computes_parameter_sensitivity() const noexcept override {
    return inner().computes_parameter_sensitivity();
  }

 private:
  void inner_arguments(const Eigen::Ref<const Eigen::VectorXd>& z,
                       const Eigen::Ref<const Eigen::VectorXd>& du,
                       const Eigen::Ref<const Eigen::VectorXd>& p,
                       Eigen::Ref<Eigen::VectorXd> inner_input,
                       Eigen::Ref<Eigen::VectorXd> inner_parameters) const noexcept override;
  void next_extra_states(const Eigen::Ref<const Eigen::VectorXd>& z,
                         const Eigen::Ref<const Eigen::VectorXd>& inner_input,
                         Eigen::Ref<Eigen::VectorXd> z_next) const noexcept override;
  void assemble(const Eigen::MatrixXd& inner_A, const Eigen::MatrixXd& inner_B,
                const Eigen::MatrixXd& inner_P, Eigen::Ref<Eigen::MatrixXd> A,
                Eigen::Ref<Eigen::MatrixXd> B,
                Eigen::Ref<Eigen::MatrixXd> P) const noexcept override;
};

}  // namespace furrow::ocp
