#pragma once
// One shooting interval as the OCP engine sees it: x_{k+1} = F(x_k, u_k, p) and its
// sensitivities. Implementations own their scratch memory, so calls never allocate; they are
// not thread-safe (one instance per solver).

#include <Eigen/Core>

namespace furrow::ocp {

class DiscreteDynamics {
 public:
  virtual ~DiscreteDynamics() = default;

  virtual int state_size() const noexcept = 0;
  virtual int input_size() const noexcept = 0;
  virtual int parameter_size() const noexcept = 0;
  /// Whether linearize() fills the parameter sensitivity (NMHE needs it, NMPC does not).
  virtual bool computes_parameter_sensitivity() const noexcept = 0;

  /// x_next = F(x, u, p).
  virtual void simulate(const Eigen::Ref<const Eigen::VectorXd>& x,
                        const Eigen::Ref<const Eigen::VectorXd>& u,
                        const Eigen::Ref<const Eigen::VectorXd>& p,
                        Eigen::Ref<Eigen::VectorXd> x_next) noexcept = 0;

  /// x_next = F(x, u, p), A = dF/dx, B = dF/du and, when computes_parameter_sensitivity(),
  /// P = dF/dp (P is left untouched otherwise and may then be empty).
  virtual void linearize(const Eigen::Ref<const Eigen::VectorXd>& x,
                         const Eigen::Ref<const Eigen::VectorXd>& u,
                         const Eigen::Ref<const Eigen::VectorXd>& p,
                         Eigen::Ref<Eigen::VectorXd> x_next, Eigen::Ref<Eigen::MatrixXd> A,
                         Eigen::Ref<Eigen::MatrixXd> B, Eigen::Ref<Eigen::MatrixXd> P) noexcept = 0;
};

}  // namespace furrow::ocp
