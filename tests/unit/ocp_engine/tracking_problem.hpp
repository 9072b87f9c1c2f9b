#pragma once
// A small tracking OCP on the paper's vehicle model for the engine tests: state (x, u_prev),
// input du (InputRateDynamics), stage cost ||x - x_ref||^2_Q + ||du||^2_R, terminal
// ||x - x_ref||^2_S, the paper's input bounds on the u_prev part of z_1..z_N, and a straight
// reference along +x.

#include <cmath>

#include "furrow/ocp/input_rate_dynamics.hpp"
#include "furrow/ocp/rk4_integrator.hpp"
#include "furrow/ocp/shooting_ocp.hpp"
#include "furrow/ocp/vehicle_kinematics.hpp"

namespace furrow::ocp::testing {

inline constexpr double kIntervalS = 0.2;
inline constexpr double kDegree = 3.14159265358979323846 / 180.0;
// Trailer wheel behind the tractor's reference point on a straight line: L^d + L^i.
inline constexpr double kTrailerOffsetM = 1.1 + 1.3;

inline LeastSquaresCost stage_cost() {
  Eigen::MatrixXd state_map = Eigen::MatrixXd::Zero(10, 10);
  state_map.topLeftCorner(7, 7).setIdentity();
  Eigen::MatrixXd input_map = Eigen::MatrixXd::Zero(10, 3);
  input_map.bottomRows(3).setIdentity();
  Eigen::VectorXd weights(10);
  weights << 2, 2, 0, 4, 4, 0, 0, 7, 7, 7;
  return LeastSquaresCost(state_map, input_map, weights.asDiagonal().toDenseMatrix());
}

inline LeastSquaresCost terminal_cost() {
  Eigen::MatrixXd state_map = Eigen::MatrixXd::Zero(7, 10);
  state_map.leftCols(7).setIdentity();
  Eigen::VectorXd weights(7);
  weights << 20, 20, 0, 40, 40, 0, 0;
  return LeastSquaresCost(state_map, Eigen::MatrixXd::Zero(7, 0),
                          weights.asDiagonal().toDenseMatrix());
}

struct TrackingProblem {
  explicit TrackingProblem(InitialState initial_state = InitialState::fixed, int horizon = 15,
                           int steps = 2)
      : integrator(VehicleKinematics{}, kIntervalS, steps),
        dynamics(integrator),
        ocp(dynamics, horizon, stage_cost(), terminal_cost(), initial_state) {
    ocp.parameters << 1.0, 1.0, 1.0, 0.0;
    for (int k = 1; k <= horizon; ++k) {
      ocp.x_lower[k].tail(3) << -35 * kDegree, -25 * kDegree, 0.0;
      ocp.x_upper[k].tail(3) << 35 * kDegree, 25 * kDegree, 100.0;
    }
    set_straight_reference(1.0);
  }

  /// The line as seen from time start_s: x^t_ref = speed * t.
  void set_straight_reference(double speed_mps, double start_s = 0.0) {
    for (int k = 0; k <= ocp.horizon(); ++k) {
      const double s = speed_mps * (start_s + kIntervalS * k);
      Eigen::VectorXd& ref = k < ocp.horizon() ? ocp.stage_reference[k] : ocp.terminal_reference;
      ref.setZero();
      ref.head(7) << s, 0.0, 0.0, s - kTrailerOffsetM, 0.0, 0.0, speed_mps;
    }
  }

  /// On the line at full speed, displaced sideways and yawed: bounds stay inactive.
  static Eigen::VectorXd displaced_state(double lateral_m, double yaw_rad) {
    Eigen::VectorXd z(10);
    z << 0.0, lateral_m, yaw_rad, -kTrailerOffsetM, lateral_m, 0.0, 1.0, 0.0, 0.0, 1.0 / 0.016;
    return z;
  }

  Rk4Integrator<VehicleKinematics> integrator;
  InputRateDynamics dynamics;
  ShootingOcp ocp;
};

}  // namespace furrow::ocp::testing
