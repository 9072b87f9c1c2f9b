#include "furrow/ocp/least_squares_cost.hpp"

#include <stdexcept>
#include <string>

namespace furrow::ocp {

namespace {
std::string shape(const Eigen::MatrixXd& m) {
  return std::to_string(m.rows()) + "x" + std::to_string(m.cols());
}
}  // namespace

LeastSquaresCost::LeastSquaresCost(Eigen::MatrixXd state_map, Eigen::MatrixXd input_map,
                                   Eigen::MatrixXd weight)
    : state_map_(std::move(state_map)),
      input_map_(std::move(input_map)),
      weight_(std::move(weight)) {
  if (weight_.rows() != weight_.cols()) {
    throw std::invalid_argument("LeastSquaresCost: weight must be square, got " + shape(weight_));
  }
  if (state_map_.rows() != weight_.rows() || input_map_.rows() != weight_.rows()) {
    throw std::invalid_argument("LeastSquaresCost: state_map " + shape(state_map_) +
                                " and input_map " + shape(input_map_) + " need " +
                                std::to_string(weight_.rows()) + " rows like the weight");
  }
  if (!weight_.allFinite() || !state_map_.allFinite() || !input_map_.allFinite()) {
    throw std::invalid_argument("LeastSquaresCost: maps and weight must be finite");
  }
  if (!weight_.isApprox(weight_.transpose(), 1e-12)) {
    throw std::invalid_argument("LeastSquaresCost: weight must be symmetric");
  }
  sparse_state_map_ = state_map_.sparseView(0.0, 0.0);
  sparse_input_map_ = input_map_.sparseView(0.0, 0.0);
  diagonal_weight_ = true;
  for (Eigen::Index j = 0; j < weight_.cols(); ++j) {
    for (Eigen::Index i = 0; i < weight_.rows(); ++i) {
      diagonal_weight_ = diagonal_weight_ && (i == j || weight_(i, j) == 0.0);
    }
  }
}

LeastSquaresCost LeastSquaresCost::on_state(const Eigen::MatrixXd& weight) {
  const Eigen::Index n = weight.rows();
  return LeastSquaresCost(Eigen::MatrixXd::Identity(n, weight.cols()), Eigen::MatrixXd::Zero(n, 0),
                          weight);
}

LeastSquaresCost LeastSquaresCost::on_state_and_input(const Eigen::MatrixXd& state_weight,
                                                      const Eigen::MatrixXd& input_weight) {
  const Eigen::Index nx = state_weight.rows();
  const Eigen::Index nu = input_weight.rows();
  Eigen::MatrixXd state_map = Eigen::MatrixXd::Zero(nx + nu, state_weight.cols());
  state_map.topRows(nx).setIdentity();
  Eigen::MatrixXd input_map = Eigen::MatrixXd::Zero(nx + nu, input_weight.cols());
  input_map.bottomRows(nu).setIdentity();
  Eigen::MatrixXd weight = Eigen::MatrixXd::Zero(nx + nu, nx + nu);
  weight.topLeftCorner(nx, nx) = state_weight;
  weight.bottomRightCorner(nu, nu) = input_weight;
  return LeastSquaresCost(std::move(state_map), std::move(input_map), std::move(weight));
}

void LeastSquaresCost::residual(const Eigen::Ref<const Eigen::VectorXd>& x,
                                const Eigen::Ref<const Eigen::VectorXd>& u,
                                const Eigen::Ref<const Eigen::VectorXd>& reference,
                                Eigen::Ref<Eigen::VectorXd> residual) const noexcept {
  residual.noalias() = sparse_state_map_ * x;
  if (input_map_.cols() > 0) residual.noalias() += sparse_input_map_ * u;
  residual -= reference;
}

double LeastSquaresCost::weighted_square(
    const Eigen::Ref<const Eigen::VectorXd>& residual) const noexcept {
  // Plain loops: Eigen's dot on a strided dynamic row costs more in setup than in arithmetic at
  // these sizes (the cost is evaluated at every feedback).
  const Eigen::Index n = weight_.rows();
  const double* w = weight_.data();
  double total = 0.0;
  if (diagonal_weight_) {  // The paper's weights: n products instead of n^2.
    for (Eigen::Index i = 0; i < n; ++i) total += residual(i) * (w[i + i * n] * residual(i));
    return total;
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    double row = 0.0;
    for (Eigen::Index j = 0; j < n; ++j) row += w[i + j * n] * residual(j);
    total += residual(i) * row;
  }
  return total;
}

double LeastSquaresCost::value(const Eigen::Ref<const Eigen::VectorXd>& x,
                               const Eigen::Ref<const Eigen::VectorXd>& u,
                               const Eigen::Ref<const Eigen::VectorXd>& reference,
                               Eigen::Ref<Eigen::VectorXd> scratch) const noexcept {
  residual(x, u, reference, scratch);
  return weighted_square(scratch);
}

}  // namespace furrow::ocp
