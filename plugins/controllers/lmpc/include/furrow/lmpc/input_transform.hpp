#pragma once
// The ISL's input maps between the real inputs u = (delta^t, delta^i, HP) and the virtual
// inputs u_z of the linear model (derivation: docs/lmpc.md).
//
// Forward (exact, from eq. (1) with w = mu v):
//   u_z1 = mu (K HP / tau) cos psi^t - w psi^t' sin psi^t,  u_z2 = ... sin + w psi^t' cos
//   u_z3 = mu (K HP / tau) cos psi^i - w psi^i' sin psi^i,  u_z4 = ... sin + w psi^i' cos
// Inverse (the consistent pair; the trailer under the paper's cos(eta delta^i + beta) ~ 1):
//   HP               = tau / (mu K) (u_z1 cos psi^t + u_z2 sin psi^t)
//   tan(kappa delta^t) = L^t (-u_z1 sin psi^t + u_z2 cos psi^t) / w^2
//   sin(eta delta^i + beta) = L^i (-u_z3 sin psi^i + u_z4 cos psi^i) / w^2
//                             - (L^d / L^t) tan(kappa delta^t)

#include "furrow/lmpc/linear_model.hpp"
#include "furrow/model/vehicle_constants.hpp"
#include "furrow/model/vehicle_layout.hpp"

namespace furrow::lmpc {

/// Traction coefficients the transforms use: the estimator's, or 1 (the paper's version).
struct Traction {
  double mu = 1.0;
  double kappa = 1.0;
  double eta = 1.0;
};

/// The actuators' ranges (paper eq. 9).
struct ActuatorBounds {
  double max_tractor_steering_rad = 35.0 * 3.14159265358979323846 / 180.0;
  double max_trailer_steering_rad = 25.0 * 3.14159265358979323846 / 180.0;
  double min_hydrostat_pct = 0.0;
  double max_hydrostat_pct = 100.0;
};

/// u_z that eq. (1) produces at state x under input u with drawbar angle beta: exact.
VirtualInput virtual_input(const model::StateVector& x, const model::InputVector& u,
                           double beta_rad, const Traction& traction,
                           const model::VehicleConstants& constants) noexcept;

/// The inverse map's outcome, after clamping to the actuator bounds.
struct ActuatorInput {
  model::InputVector input = model::InputVector::Zero();
  bool clamped_delta_t = false;  ///< The transform asked for more than +-35 deg.
  bool clamped_delta_i = false;  ///< More than +-25 deg, or |sin(eta delta^i + beta)| > 1.
  bool clamped_hp = false;       ///< Outside 0..100 %.
  bool steering_held = false;    ///< |w| < min_steering_speed_mps: steering held.
};

/// The inverse input map. Below `min_steering_speed_mps` of ground speed the steering angles
/// are not computable (w^2 in the denominator): they keep `held_steering` (delta^t, delta^i,
/// clamped to the bounds), while HP still follows the linear design. Always finite when the
/// arguments are finite.
ActuatorInput to_actuator_input(const VirtualInput& u_z, const model::StateVector& x,
                                double beta_rad, const Traction& traction,
                                const model::VehicleConstants& constants,
                                const ActuatorBounds& bounds, double min_steering_speed_mps,
                                const Eigen::Vector2d& held_steering_rad) noexcept;

/// delta^i that turns the trailer wheel's heading at the rate u_z asks for, one period ahead.
/// The wheel heads along psi^i = psi^L - delta^i, psi^L = psi^t - beta the yaw of the link at
/// the hitch, so psi^i' = psi^L' - delta^i'. psi^L' is eq. (1)'s trailer yaw rate at the
/// measured beta with the steering held at `held_delta_i_rad` (eq. (1) was derived for a held
/// delta^i), taken with the tractor steering `tractor_steering_rad` about to be applied; the
/// wanted rate is the perpendicular part of (u_z3, u_z4) over w. Unclamped; finite for finite
/// arguments and |w| > 0.
double wheel_heading_trailer_steering(const VirtualInput& u_z, const model::StateVector& x,
                                      double beta_rad, double tractor_steering_rad,
                                      double held_delta_i_rad, const Traction& traction,
                                      const model::VehicleConstants& constants,
                                      double period_s) noexcept;

}  // namespace furrow::lmpc
