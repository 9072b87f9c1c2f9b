#include "furrow/ocp/shooting_ocp.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "furrow/ocp/ocp_qp.hpp"

namespace furrow::ocp {

namespace {
void require(bool condition, const std::string& message) {
  if (!condition) throw std::invalid_argument("ShootingOcp: " + message);
}
bool sized(const std::vector<Eigen::VectorXd>& vectors, std::size_t count, Eigen::Index size) {
  if (vectors.size() != count) return false;
  for (const auto& v : vectors) {
    if (v.size() != size) return false;
  }
  return true;
}
bool ordered(const std::vector<Eigen::VectorXd>& lower, const std::vector<Eigen::VectorXd>& upper) {
  for (std::size_t k = 0; k < lower.size(); ++k) {
    if ((lower[k].array() > upper[k].array()).any()) return false;
    if (lower[k].hasNaN() || upper[k].hasNaN()) return false;
  }
  return true;
}
}  // namespace

ShootingOcp::ShootingOcp(DiscreteDynamics& dynamics, int horizon, LeastSquaresCost stage_cost,
                         LeastSquaresCost terminal_cost, InitialState initial_state)
    : dynamics_(dynamics),
      horizon_(horizon),
      nx_(dynamics.state_size()),
      nu_(dynamics.input_size()),
      np_(dynamics.parameter_size()),
      stage_cost_(std::move(stage_cost)),
      terminal_cost_(std::move(terminal_cost)),
      initial_state_(initial_state) {
  require(horizon_ >= 1, "horizon must be >= 1, got " + std::to_string(horizon_));
  require(nx_ >= 1 && nu_ >= 1 && np_ >= 0, "dynamics need nx >= 1, nu >= 1, np >= 0");
  require(stage_cost_.state_size() == nx_ && stage_cost_.input_size() == nu_,
          "stage cost maps take " + std::to_string(stage_cost_.state_size()) + " states and " +
              std::to_string(stage_cost_.input_size()) + " inputs, dynamics have " +
              std::to_string(nx_) + " and " + std::to_string(nu_));
  require(terminal_cost_.state_size() == nx_ && terminal_cost_.input_size() == 0,
          "terminal cost must take " + std::to_string(nx_) + " states and no input");
  stage_reference.assign(horizon_, Eigen::VectorXd::Zero(stage_cost_.residual_size()));
  terminal_reference = Eigen::VectorXd::Zero(terminal_cost_.residual_size());
  parameters = Eigen::VectorXd::Zero(np_);
  x_lower.assign(horizon_ + 1, Eigen::VectorXd::Constant(nx_, -kInfinity));
  x_upper.assign(horizon_ + 1, Eigen::VectorXd::Constant(nx_, kInfinity));
  u_lower.assign(horizon_, Eigen::VectorXd::Constant(nu_, -kInfinity));
  u_upper.assign(horizon_, Eigen::VectorXd::Constant(nu_, kInfinity));
  arrival_weight = Eigen::MatrixXd::Zero(nx_, nx_);
  arrival_state = Eigen::VectorXd::Zero(nx_);
  stage_scratch_ = Eigen::VectorXd::Zero(stage_cost_.residual_size());
  terminal_scratch_ = Eigen::VectorXd::Zero(terminal_cost_.residual_size());
  state_scratch_ = Eigen::VectorXd::Zero(nx_);
  next_state_scratch_ = Eigen::VectorXd::Zero(nx_);
}

double ShootingOcp::objective(const ShootingTrajectory& w) const noexcept {
  double total = 0.0;
  for (int k = 0; k < horizon_; ++k) {
    total += stage_cost_.value(w.x[k], w.u[k], stage_reference[k], stage_scratch_);
  }
  total +=
      terminal_cost_.value(w.x[horizon_], Eigen::VectorXd(), terminal_reference, terminal_scratch_);
  if (initial_state_ == InitialState::free_with_arrival_cost) {
    state_scratch_ = w.x[0] - arrival_state;
    for (int i = 0; i < nx_; ++i)
      total += state_scratch_(i) * arrival_weight.row(i).dot(state_scratch_);
  }
  return total;
}

double ShootingOcp::max_gap(const ShootingTrajectory& w) const noexcept {
  double gap = 0.0;
  for (int k = 0; k < horizon_; ++k) {
    dynamics_.simulate(w.x[k], w.u[k], parameters, next_state_scratch_);
    gap = std::max(gap, (next_state_scratch_ - w.x[k + 1]).lpNorm<Eigen::Infinity>());
  }
  return gap;
}

bool ShootingOcp::sizes_intact() const noexcept {
  return sized(stage_reference, horizon_, stage_cost_.residual_size()) &&
         terminal_reference.size() == terminal_cost_.residual_size() && parameters.size() == np_ &&
         sized(x_lower, horizon_ + 1, nx_) && sized(x_upper, horizon_ + 1, nx_) &&
         sized(u_lower, horizon_, nu_) && sized(u_upper, horizon_, nu_) &&
         arrival_weight.rows() == nx_ && arrival_weight.cols() == nx_ &&
         arrival_state.size() == nx_;
}

bool ShootingOcp::bounds_consistent() const noexcept {
  return ordered(x_lower, x_upper) && ordered(u_lower, u_upper);
}

}  // namespace furrow::ocp
