#pragma once
// Turns a model's parameters into decision variables of an estimator, so the same shooting
// QP carries them:
//   - a `constant` parameter becomes an extra state with p_{k+1} = p_k (estimated once per
//     window, as traction in the paper's MHE);
//   - a `per_interval` parameter becomes an extra input, held over one interval like the model's
//     own inputs (for a quantity that is measured every sample and changes within the window);
//   - an `unused` parameter is one the inner model takes from elsewhere (e.g. the hitch angle
//     computed from the state): it is not a decision variable and is passed as 0.
//
//   z = (x, p_constant),  w = (u, p_per_interval),
//   z_next = (F(x, u, p), p_constant).
//
// The sensitivities are assembled from the inner model's A, B and parameter sensitivity P (its
// AutoDiff derivatives) by the shared AugmentedDynamics: nothing is differentiated here.

#include <Eigen/Core>
#include <vector>

#include "furrow/ocp/augmented_dynamics.hpp"

namespace furrow::ocp {

enum class ParameterRole { constant, per_interval, unused };

class MheAugmentedDynamics final : public AugmentedDynamics {
 public:
  /// `inner` must outlive this object and compute its parameter sensitivity; `roles` has one
  /// entry per inner parameter. Throws std::invalid_argument otherwise. Allocates scratch here.
  MheAugmentedDynamics(DiscreteDynamics& inner, std::vector<ParameterRole> roles);

  int state_size() const noexcept override {
    return model_state_size() + static_cast<int>(constant_.size());
  }
  int input_size() const noexcept override {
    return model_input_size() + static_cast<int>(per_interval_.size());
  }
  /// (z, w) carry everything: linearize()/simulate() ignore `p` (it may be empty).
  int parameter_size() const noexcept override { return 0; }
  bool computes_parameter_sensitivity() const noexcept override { return false; }

  /// Inner parameter index of each augmented state z(nx + i).
  const std::vector<int>& constant_parameters() const noexcept { return constant_; }
  /// Inner parameter index of each augmented input w(nu + i).
  const std::vector<int>& per_interval_parameters() const noexcept { return per_interval_; }

  /// The inner model's parameter vector held by (z, w).
  void gather_parameters(const Eigen::Ref<const Eigen::VectorXd>& z,
                         const Eigen::Ref<const Eigen::VectorXd>& w,
                         Eigen::Ref<Eigen::VectorXd> p) const noexcept;

 private:
  void inner_arguments(const Eigen::Ref<const Eigen::VectorXd>& z,
                       const Eigen::Ref<const Eigen::VectorXd>& w,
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

  std::vector<int> constant_;
  std::vector<int> per_interval_;
};

}  // namespace furrow::ocp
