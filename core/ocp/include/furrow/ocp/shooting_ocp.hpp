#pragma once
// A multiple-shooting optimal control problem over N intervals, as plain data:
//
//   min  sum_{k<N} l(x_k, u_k; y_ref_k) + l_N(x_N; y_ref_N) [+ ||x_0 - x_bar||^2_P]
//   s.t. x_{k+1} = F(x_k, u_k, p)                 (the DiscreteDynamics)
//        x_lower_k <= x_k <= x_upper_k, u_lower_k <= u_k <= u_upper_k
//        x_0 = x_hat                               (InitialState::fixed, NMPC)
//   or   x_0 free, arrival cost ||x_0 - x_bar||^2_P  (InitialState::free_with_arrival_cost, NMHE)
//
// with least-squares costs l, l_N and parameters p fixed over the horizon. Sizes are fixed at
// construction; afterwards a caller edits values (references, parameters, bounds, arrival
// cost) between solves and never resizes them.

#include <Eigen/Core>
#include <vector>

#include "furrow/ocp/discrete_dynamics.hpp"
#include "furrow/ocp/least_squares_cost.hpp"
#include "furrow/ocp/shooting_trajectory.hpp"

namespace furrow::ocp {

enum class InitialState { fixed, free_with_arrival_cost };

class ShootingOcp {
 public:
  /// `dynamics` must outlive the problem. The terminal cost has no input (input_size 0).
  /// Throws std::invalid_argument naming any size mismatch.
  ShootingOcp(DiscreteDynamics& dynamics, int horizon, LeastSquaresCost stage_cost,
              LeastSquaresCost terminal_cost, InitialState initial_state = InitialState::fixed);

  int horizon() const noexcept { return horizon_; }
  int state_size() const noexcept { return nx_; }
  int input_size() const noexcept { return nu_; }
  int parameter_size() const noexcept { return np_; }
  InitialState initial_state() const noexcept { return initial_state_; }
  DiscreteDynamics& dynamics() const noexcept { return dynamics_; }
  const LeastSquaresCost& stage_cost() const noexcept { return stage_cost_; }
  const LeastSquaresCost& terminal_cost() const noexcept { return terminal_cost_; }

  /// NLP objective of `trajectory` (allocation-free).
  double objective(const ShootingTrajectory& trajectory) const noexcept;
  /// Max-norm of the multiple-shooting gaps F(x_k, u_k, p) - x_{k+1} (integrates; allocation-free).
  double max_gap(const ShootingTrajectory& trajectory) const noexcept;
  /// Whether every vector still has its construction size and every lower <= upper.
  bool sizes_intact() const noexcept;
  bool bounds_consistent() const noexcept;

  std::vector<Eigen::VectorXd> stage_reference;  ///< N of stage_cost().residual_size().
  Eigen::VectorXd terminal_reference;            ///< terminal_cost().residual_size().
  Eigen::VectorXd parameters;                    ///< np, held over the horizon.
  std::vector<Eigen::VectorXd> x_lower;          ///< N+1 of nx; -inf where unbounded.
  std::vector<Eigen::VectorXd> x_upper;          ///< N+1 of nx; +inf where unbounded.
  std::vector<Eigen::VectorXd> u_lower;          ///< N of nu.
  std::vector<Eigen::VectorXd> u_upper;          ///< N of nu.
  Eigen::MatrixXd arrival_weight;                ///< nx x nx; used with a free initial state.
  Eigen::VectorXd arrival_state;                 ///< nx, x_bar.

 private:
  DiscreteDynamics& dynamics_;
  int horizon_;
  int nx_;
  int nu_;
  int np_;
  LeastSquaresCost stage_cost_;
  LeastSquaresCost terminal_cost_;
  InitialState initial_state_;
  mutable Eigen::VectorXd stage_scratch_;
  mutable Eigen::VectorXd terminal_scratch_;
  mutable Eigen::VectorXd state_scratch_;
  mutable Eigen::VectorXd next_state_scratch_;
};

}  // namespace furrow::ocp
