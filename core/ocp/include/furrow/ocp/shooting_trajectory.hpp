#pragma once
// The primal iterate of a multiple-shooting OCP: states at N+1 nodes, inputs on N intervals.

#include <Eigen/Core>
#include <vector>

namespace furrow::ocp {

struct ShootingTrajectory {
  ShootingTrajectory() = default;
  ShootingTrajectory(int horizon, int state_size, int input_size)
      : x(horizon + 1, Eigen::VectorXd::Zero(state_size)),
        u(horizon, Eigen::VectorXd::Zero(input_size)) {}

  int horizon() const noexcept { return static_cast<int>(u.size()); }
  bool all_finite() const noexcept {
    for (const auto& v : x) {
      if (!v.allFinite()) return false;
    }
    for (const auto& v : u) {
      if (!v.allFinite()) return false;
    }
    return true;
  }

  std::vector<Eigen::VectorXd> x;  ///< N+1 of nx.
  std::vector<Eigen::VectorXd> u;  ///< N of nu.
};

}  // namespace furrow::ocp
