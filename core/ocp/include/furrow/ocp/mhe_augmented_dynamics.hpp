#pragma once
// Turns a model's parameters into decision variables of an estimator, so the same shooting
// QP carries them:
//   - a `constant` parameter becomes an extra state with p_{k+1} = p_k (estimated once per
//     window, as traction in the paper's MHE);
//   - a `per_interval` parameter becomes an extra input, held over one interval like the model's
//     own inputs (for a quantity that is measured every sample and changes within the window).
//
//   z = (x, p_constant),  w = (u, p_per_interval),
//   z_next = (F(x, u, p), p_constant).
//
// The sensitivities are assembled from the inner model's A, B and parameter sensitivity P (its
// AutoDiff derivatives): nothing is differentiated here.

#include <Eigen/Core>
#include <vector>

#include "furrow/ocp/discrete_dynamics.hpp"

namespace furrow::ocp {

enum class ParameterRole { constant, per_interval };

class MheAugmentedDynamics final : public DiscreteDynamics {
 public:
  /// `inner` must outlive this object and compute its parameter sensitivity; `roles` has one
  /// entry per inner parameter. Throws std::invalid_argument otherwise. Allocates scratch here.
  MheAugmentedDynamics(DiscreteDynamics& inner, std::vector<ParameterRole> roles);

  int state_size() const noexcept override { return nx_ + static_cast<int>(constant_.size()); }
  int input_size() const noexcept override { return nu_ + static_cast<int>(per_interval_.size()); }
  int parameter_size() const noexcept override { return 0; }
  bool computes_parameter_sensitivity() const noexcept override { return false; }

  int model_state_size() const noexcept { return nx_; }
  int model_input_size() const noexcept { return nu_; }
  /// Inner parameter index of each augmented state z(nx + i).
  const std::vector<int>& constant_parameters() const noexcept { return constant_; }
  /// Inner parameter index of each augmented input w(nu + i).
  const std::vector<int>& per_interval_parameters() const noexcept { return per_interval_; }

  /// The inner model's parameter vector held by (z, w).
  void gather_parameters(const Eigen::Ref<const Eigen::VectorXd>& z,
                         const Eigen::Ref<const Eigen::VectorXd>& w,
                         Eigen::Ref<Eigen::VectorXd> p) const noexcept;

  /// `p` is ignored (the augmented model has no parameters; it may be empty).
  void simulate(const Eigen::Ref<const Eigen::VectorXd>& z,
                const Eigen::Ref<const Eigen::VectorXd>& w,
                const Eigen::Ref<const Eigen::VectorXd>& p,
                Eigen::Ref<Eigen::VectorXd> z_next) noexcept override;

  void linearize(const Eigen::Ref<const Eigen::VectorXd>& z,
                 const Eigen::Ref<const Eigen::VectorXd>& w,
                 const Eigen::Ref<const Eigen::VectorXd>& p, Eigen::Ref<Eigen::VectorXd> z_next,
                 Eigen::Ref<Eigen::MatrixXd> A, Eigen::Ref<Eigen::MatrixXd> B,
                 Eigen::Ref<Eigen::MatrixXd> P) noexcept override;

 private:
  DiscreteDynamics& inner_;
  int nx_;
  int nu_;
  int np_;
  std::vector<int> constant_;
  std::vector<int> per_interval_;
  Eigen::VectorXd parameters_;
  Eigen::VectorXd x_next_;
  Eigen::MatrixXd inner_A_;
  Eigen::MatrixXd inner_B_;
  Eigen::MatrixXd inner_P_;
};

}  // namespace furrow::ocp
