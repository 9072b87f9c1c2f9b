#pragma once
// The paper's NMPC problem (eq. 9) as a ShootingOcp, in an input-rate formulation over eq. (1)
// driven through the actuators' lags (LaggedVehicleKinematics):
//   z = (x^t, y^t, psi^t, x^i, y^i, psi^i, v,  a = actuator positions (delta^t, delta^i, HP),
//        c_prev = previous commands)                                                nx = 13
//   du = change of the command c over one interval                                   nu = 3
//   stage    ||x_k - x_ref(t + k dt)||^2_Q + ||du_k||^2_R                       k = 0..N-1
//   terminal ||x_N - x_ref(t + N dt)||^2_S
//   bounds   on the command c_k = c_prev_k + du_k, i.e. on the c_prev part of z_{k+1},
//            and |du_k| <= rate limit x interval (the actuators' rate limits)
//   z_0 = (x_hat, the actuator positions at t_k (ActuatorObserver), the last command).
// It also builds the feed-forward guess used at a start from standstill and after a jump.

#include "furrow/model/vehicle_constants.hpp"
#include "furrow/model/vehicle_layout.hpp"
#include "furrow/nmpc/nmpc_settings.hpp"
#include "furrow/ocp/input_rate_dynamics.hpp"
#include "furrow/ocp/lagged_vehicle_kinematics.hpp"
#include "furrow/ocp/rk4_integrator.hpp"
#include "furrow/ocp/shooting_ocp.hpp"
#include "furrow/ocp/vehicle_kinematics.hpp"
#include "furrow/reference/reference.hpp"

namespace furrow::nmpc {

inline constexpr int kAugmentedStateSize = model::kStateSize + 2 * model::kInputSize;
/// Where z holds the actuator positions a and the previous commands c_prev.
inline constexpr int kActuatorOffset = model::kStateSize;
inline constexpr int kCommandOffset = model::kStateSize + model::kInputSize;
using AugmentedState = Eigen::Matrix<double, kAugmentedStateSize, 1>;

class NmpcProblem {
 public:
  /// Throws std::invalid_argument for inconsistent settings.
  NmpcProblem(const NmpcSettings& settings, const model::VehicleConstants& vehicle);
  NmpcProblem(const NmpcProblem&) = delete;
  NmpcProblem& operator=(const NmpcProblem&) = delete;

  ocp::ShootingOcp& ocp() noexcept { return ocp_; }
  const ocp::ShootingOcp& ocp() const noexcept { return ocp_; }
  int horizon() const noexcept { return ocp_.horizon(); }
  double interval_s() const noexcept { return interval_s_; }

  /// z_0 from the estimate (x, p), the actuator positions and the last command. With the
  /// link_yaw articulation the trailer-yaw slot holds the hitch link's yaw psi^t - beta; with
  /// model.trailer_start = "hitch" the trailer wheel is placed by the hitch geometry.
  AugmentedState initial_state(const model::StateVector& x, const model::ParameterVector& p,
                               const model::InputVector& actuators,
                               const model::InputVector& last_command) const noexcept;
  /// Per-stage bound on |du|: each actuator's rate limit times the shooting interval.
  Eigen::Vector3d input_step_bound() const noexcept;

  /// Stage k tracks reference.at(time_s + k dt), the terminal node reference.at(time_s + N dt).
  void set_reference(const reference::Reference& reference, double time_s) noexcept;
  void set_parameters(const model::ParameterVector& parameters) noexcept;
  /// The applied input clamped into the actuator bounds.
  model::InputVector clamp_input(const model::InputVector& u) const noexcept;

  /// A guess without gaps from z_0: commands from the reference (HP = v_ref / K, tractor
  /// steering from the reference yaw rate, trailer steering 0), clamped to the bounds, reached
  /// from z_0's last command within the rate bounds, and integrated from z_0 with the current
  /// parameters.
  void feedforward_guess(const reference::Reference& reference, double time_s,
                         const AugmentedState& z0, ocp::ShootingTrajectory& guess) noexcept;

 private:
  model::VehicleConstants vehicle_;
  NmpcSettings settings_;
  double interval_s_;
  ocp::Rk4Integrator<ocp::LaggedVehicleKinematics> integrator_;
  ocp::InputRateDynamics dynamics_;
  ocp::ShootingOcp ocp_;
};

}  // namespace furrow::nmpc
