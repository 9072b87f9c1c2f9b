#include "furrow/lmpc/input_transform.hpp"

#include <algorithm>
#include <cmath>

#include "furrow/model/adaptive_kinematic_model.hpp"

namespace furrow::lmpc {

namespace fm = furrow::model;

VirtualInput virtual_input(const fm::StateVector& x, const fm::InputVector& u, double beta_rad,
                           const Traction& traction, const fm::VehicleConstants& c) noexcept {
  fm::ParameterVector p;
  p << traction.mu, traction.kappa, traction.eta, beta_rad;
  const fm::StateVector xdot = fm::derivative<double>(x, u, p, c);
  const double w = traction.mu * x(fm::state::v);
  // mu v' + w / tau: the drag term -w/tau belongs to A, the rest is the input.
  const double longitudinal = traction.mu * xdot(fm::state::v) + w / c.speed_time_constant_s;
  const double ct = std::cos(x(fm::state::psit));
  const double st = std::sin(x(fm::state::psit));
  const double ci = std::cos(x(fm::state::psii));
  const double si = std::sin(x(fm::state::psii));
  const double tractor_turn = w * xdot(fm::state::psit);
  const double trailer_turn = w * xdot(fm::state::psii);
  VirtualInput u_z;
  u_z << longitudinal * ct - tractor_turn * st, longitudinal * st + tractor_turn * ct,
      longitudinal * ci - trailer_turn * si, longitudinal * si + trailer_turn * ci;
  return u_z;
}

ActuatorInput to_actuator_input(const VirtualInput& u_z, const fm::StateVector& x, double beta_rad,
                                const Traction& traction, const fm::VehicleConstants& c,
                                const ActuatorBounds& bounds, double min_steering_speed_mps,
                                const Eigen::Vector2d& held_steering_rad) noexcept {
  ActuatorInput out;
  const double ct = std::cos(x(fm::state::psit));
  const double st = std::sin(x(fm::state::psit));
  const double ci = std::cos(x(fm::state::psii));
  const double si = std::sin(x(fm::state::psii));

  const double hp_pct = c.speed_time_constant_s / (traction.mu * c.hydrostat_gain_mps_per_pct) *
                        (u_z(0) * ct + u_z(1) * st);
  const double tmax = bounds.max_tractor_steering_rad;
  const double imax = bounds.max_trailer_steering_rad;

  double delta_t_rad = 0.0;
  double delta_i_rad = 0.0;
  const double w = traction.mu * x(fm::state::v);
  if (std::abs(w) < min_steering_speed_mps) {
    out.steering_held = true;
    delta_t_rad = std::clamp(held_steering_rad(0), -tmax, tmax);
    delta_i_rad = std::clamp(held_steering_rad(1), -imax, imax);
  } else {
    const double w2 = w * w;
    const double tan_kd = c.tractor_wheelbase_m * (-u_z(0) * st + u_z(1) * ct) / w2;
    const double wanted_delta_t_rad = std::atan(tan_kd) / traction.kappa;
    delta_t_rad = std::clamp(wanted_delta_t_rad, -tmax, tmax);
    out.clamped_delta_t = delta_t_rad != wanted_delta_t_rad;
    // The trailer compensates the tractor's yaw through the steering actually applied.
    const double applied_tan_kd = std::tan(traction.kappa * delta_t_rad);
    const double sine = c.trailer_length_m * (-u_z(2) * si + u_z(3) * ci) / w2 -
                        c.hitch_offset_m / c.tractor_wheelbase_m * applied_tan_kd;
    const double bounded_sine = std::clamp(sine, -1.0, 1.0);
    const double wanted_delta_i_rad = (std::asin(bounded_sine) - beta_rad) / traction.eta;
    delta_i_rad = std::clamp(wanted_delta_i_rad, -imax, imax);
    out.clamped_delta_i = bounded_sine != sine || delta_i_rad != wanted_delta_i_rad;
  }
  const double hp_clamped = std::clamp(hp_pct, bounds.min_hydrostat_pct, bounds.max_hydrostat_pct);
  out.clamped_hp = hp_clamped != hp_pct;
  out.input << delta_t_rad, delta_i_rad, hp_clamped;
  return out;
}

double wheel_heading_trailer_steering(const VirtualInput& u_z, const fm::StateVector& x,
                                      double beta_rad, double tractor_steering_rad,
                                      double held_delta_i_rad, const Traction& traction,
                                      const fm::VehicleConstants& c, double period_s) noexcept {
  fm::ParameterVector p;
  p << traction.mu, traction.kappa, traction.eta, beta_rad;
  fm::InputVector held;
  held << tractor_steering_rad, held_delta_i_rad, 0.0;
  const double link_rate = fm::derivative<double>(x, held, p, c)(fm::state::psii);
  const double w = traction.mu * x(fm::state::v);
  const double wanted_rate =
      (-u_z(2) * std::sin(x(fm::state::psii)) + u_z(3) * std::cos(x(fm::state::psii))) / w;
  return held_delta_i_rad + period_s * (link_rate - wanted_rate);
}

}  // namespace furrow::lmpc
