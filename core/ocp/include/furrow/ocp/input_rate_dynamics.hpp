#pragma once
// Turns a model with input u into one whose input is the change du, so that a least-squares
// cost can weight du (paper eq. 9) while the QP keeps plain box bounds:
//   z = (x, u_prev),  du input,  u = u_prev + du,
//   z_next = (F(x, u_prev + du, p), u_prev + du).
// Bounds on the applied input u_k become state bounds on the u_prev part of z_{k+1}.

#include <Eigen/Core>

#include "furrow/ocp/discrete_dynamics.hpp"

namespace furrow::ocp {

class InputRateDynamics final : public DiscreteDynamics {
 public:
  /// `inner` must outlive this object. Allocates its scratch memory here.
  explicit InputRateDynamics(DiscreteDynamics& inner);

  int state_size() const noexcept override { return nx_ + nu_; }
  int input_size() const noexcept override { return nu_; }
  int parameter_size() const noexcept override { return inner_.parameter_size(); }
  bool computes_parameter_sensitivity() const noexcept override {
    return inner_.computes_parameter_sensitivity();
  }
  /// Size of the inner model's state (the leading block of z).
  int model_state_size() const noexcept { return nx_; }

  void simulate(const Eigen::Ref<const Eigen::VectorXd>& z,
                const Eigen::Ref<const Eigen::VectorXd>& du,
                const Eigen::Ref<const Eigen::VectorXd>& p,
                Eigen::Ref<Eigen::VectorXd> z_next) noexcept override;

  void linearize(const Eigen::Ref<const Eigen::VectorXd>& z,
                 const Eigen::Ref<const Eigen::VectorXd>& du,
                 const Eigen::Ref<const Eigen::VectorXd>& p, Eigen::Ref<Eigen::VectorXd> z_next,
                 Eigen::Ref<Eigen::MatrixXd> A, Eigen::Ref<Eigen::MatrixXd> B,
                 Eigen::Ref<Eigen::MatrixXd> P) noexcept override;

 private:
  DiscreteDynamics& inner_;
  int nx_;
  int nu_;
  Eigen::VectorXd applied_input_;
  Eigen::VectorXd x_next_;
  Eigen::MatrixXd inner_A_;
  Eigen::MatrixXd inner_B_;
  Eigen::MatrixXd inner_P_;
};

}  // namespace furrow::ocp
