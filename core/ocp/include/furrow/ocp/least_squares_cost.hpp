#pragma once
// A linear least-squares stage or terminal cost, as in acados' LINEAR_LS:
//   l(x, u) = || Vx x + Vu u - y_ref ||^2_W      (no factor 1/2: the paper's ||.||^2_Q)
// For such a cost the Gauss-Newton Hessian is exact: [Vx Vu]' 2W [Vx Vu].

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace furrow::ocp {

class LeastSquaresCost {
 public:
  LeastSquaresCost() = default;
  /// state_map: ny x nx, input_map: ny x nu (nu = 0 for a terminal cost), weight: ny x ny
  /// symmetric positive semi-definite. Throws std::invalid_argument naming the mismatch.
  LeastSquaresCost(Eigen::MatrixXd state_map, Eigen::MatrixXd input_map, Eigen::MatrixXd weight);

  /// Cost that weights x - x_ref with `weight` (and u - u_ref with `input_weight` when given).
  static LeastSquaresCost on_state(const Eigen::MatrixXd& weight);
  static LeastSquaresCost on_state_and_input(const Eigen::MatrixXd& state_weight,
                                             const Eigen::MatrixXd& input_weight);

  int residual_size() const noexcept { return static_cast<int>(weight_.rows()); }
  int state_size() const noexcept { return static_cast<int>(state_map_.cols()); }
  int input_size() const noexcept { return static_cast<int>(input_map_.cols()); }
  const Eigen::MatrixXd& state_map() const noexcept { return state_map_; }
  const Eigen::MatrixXd& input_map() const noexcept { return input_map_; }
  const Eigen::MatrixXd& weight() const noexcept { return weight_; }

  /// residual = Vx x + Vu u - reference; `u` is ignored (may be empty) when input_size() == 0.
  void residual(const Eigen::Ref<const Eigen::VectorXd>& x,
                const Eigen::Ref<const Eigen::VectorXd>& u,
                const Eigen::Ref<const Eigen::VectorXd>& reference,
                Eigen::Ref<Eigen::VectorXd> residual) const noexcept;
  /// residual' W residual.
  double weighted_square(const Eigen::Ref<const Eigen::VectorXd>& residual) const noexcept;
  /// Value at (x, u), using `scratch` (residual_size()) so that nothing is allocated.
  double value(const Eigen::Ref<const Eigen::VectorXd>& x,
               const Eigen::Ref<const Eigen::VectorXd>& u,
               const Eigen::Ref<const Eigen::VectorXd>& reference,
               Eigen::Ref<Eigen::VectorXd> scratch) const noexcept;

 private:
  Eigen::MatrixXd state_map_;
  Eigen::MatrixXd input_map_;
  Eigen::MatrixXd weight_;
  // The maps' nonzeros, for residual(): the NMPC's maps select states and inputs, so a dense
  // product would spend nearly all of its work on zeros. Same sums in the same order.
  Eigen::SparseMatrix<double, Eigen::RowMajor> sparse_state_map_;
  Eigen::SparseMatrix<double, Eigen::RowMajor> sparse_input_map_;
  bool diagonal_weight_ = false;  ///< Every off-diagonal entry of weight_ is exactly zero.
};

}  // namespace furrow::ocp
