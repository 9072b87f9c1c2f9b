#pragma once
// The part every wrapper that augments a model shares: z = (x, extra states), the inner model
// F(x, u, p) evaluated on the leading block of z with an input and parameters that the wrapper
// derives from (z, w, p), and its AutoDiff sensitivities assembled into the augmented ones.
// Derived classes say only how the arguments map and how the blocks assemble; nothing is
// differentiated here. Scratch is allocated at construction; calls never allocate.

#include <Eigen/Core>

#include "furrow/ocp/discrete_dynamics.hpp"

namespace furrow::ocp {

class AugmentedDynamics : public DiscreteDynamics {
 public:
  /// Size of the inner model's state (the leading block of z).
  int model_state_size() const noexcept { return nx_; }
  int model_input_size() const noexcept { return nu_; }

  void simulate(const Eigen::Ref<const Eigen::VectorXd>& z,
                const Eigen::Ref<const Eigen::VectorXd>& w,
                const Eigen::Ref<const Eigen::VectorXd>& p,
                Eigen::Ref<Eigen::VectorXd> z_next) noexcept final;

  void linearize(const Eigen::Ref<const Eigen::VectorXd>& z,
                 const Eigen::Ref<const Eigen::VectorXd>& w,
                 const Eigen::Ref<const Eigen::VectorXd>& p, Eigen::Ref<Eigen::VectorXd> z_next,
                 Eigen::Ref<Eigen::MatrixXd> A, Eigen::Ref<Eigen::MatrixXd> B,
                 Eigen::Ref<Eigen::MatrixXd> P) noexcept final;

 protected:
  /// `inner` must outlive this object; its parameter sensitivity is computed when it offers one.
  explicit AugmentedDynamics(DiscreteDynamics& inner);

  /// The inner model's input and parameters for the augmented (z, w, p).
  virtual void inner_arguments(const Eigen::Ref<const Eigen::VectorXd>& z,
                               const Eigen::Ref<const Eigen::VectorXd>& w,
                               const Eigen::Ref<const Eigen::VectorXd>& p,
                               Eigen::Ref<Eigen::VectorXd> inner_input,
                               Eigen::Ref<Eigen::VectorXd> inner_parameters) const noexcept = 0;
  /// z_next's trailing block (its head already holds the inner model's x_next).
  virtual void next_extra_states(const Eigen::Ref<const Eigen::VectorXd>& z,
                                 const Eigen::Ref<const Eigen::VectorXd>& inner_input,
                                 Eigen::Ref<Eigen::VectorXd> z_next) const noexcept = 0;
  /// The augmented A, B (and P) from the inner model's (P is inner_P() only when
  /// inner().computes_parameter_sensitivity()).
  virtual void assemble(const Eigen::MatrixXd& inner_A, const Eigen::MatrixXd& inner_B,
                        const Eigen::MatrixXd& inner_P, Eigen::Ref<Eigen::MatrixXd> A,
                        Eigen::Ref<Eigen::MatrixXd> B,
                        Eigen::Ref<Eigen::MatrixXd> P) const noexcept = 0;

  const DiscreteDynamics& inner() const noexcept { return inner_; }

 private:
  DiscreteDynamics& inner_;
  int nx_;
  int nu_;
  Eigen::VectorXd inner_input_;
  Eigen::VectorXd inner_parameters_;
  Eigen::VectorXd x_next_;
  Eigen::MatrixXd inner_A_;
  Eigen::MatrixXd inner_B_;
  Eigen::MatrixXd inner_P_;
};

}  // namespace furrow::ocp
