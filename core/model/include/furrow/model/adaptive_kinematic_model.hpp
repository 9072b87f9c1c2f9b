#pragma once
// The paper's adaptive kinematic model, eq. (1), and its output map, eq. (5).
// Templated on the scalar so that Eigen::AutoDiffScalar gives every derivative.

#include <cmath>

#include "furrow/model/trigonometry.hpp"
#include "furrow/model/vehicle_constants.hpp"
#include "furrow/model/vehicle_layout.hpp"

namespace furrow::model {

/// xdot = f(x, u, p) of eq. (1).
template <class Scalar>
State<Scalar> derivative(const State<Scalar>& x, const Input<Scalar>& u,
                         const Parameters<Scalar>& p, const VehicleConstants& c) {
  const Scalar ground_speed = p(param::mu) * x(state::v);
  const Scalar tractor_steer_angle = p(param::kappa) * u(input::delta_t);
  const Scalar tractor_steer = tangent(tractor_steer_angle);
  const Scalar trailer_angle = p(param::eta) * u(input::delta_i) + p(param::beta);
  const SinCos<Scalar> tractor_heading = sin_cos(x(state::psit));
  const SinCos<Scalar> trailer_heading = sin_cos(x(state::psii));
  const SinCos<Scalar> trailer = sin_cos(trailer_angle);

  State<Scalar> xdot;
  xdot(state::xt) = ground_speed * tractor_heading.cos;
  xdot(state::yt) = ground_speed * tractor_heading.sin;
  xdot(state::psit) = ground_speed * tractor_steer / c.tractor_wheelbase_m;
  xdot(state::xi) = ground_speed * trailer_heading.cos;
  xdot(state::yi) = ground_speed * trailer_heading.sin;
  xdot(state::psii) =
      ground_speed / c.trailer_length_m *
      (trailer.sin + c.hitch_offset_m / c.tractor_wheelbase_m * tractor_steer * trailer.cos);
  xdot(state::v) = -x(state::v) / c.speed_time_constant_s +
                   c.hydrostat_gain_mps_per_pct / c.speed_time_constant_s * u(input::hp);
  return xdot;
}

/// y = h(x, u, p) of eq. (5).
template <class Scalar>
Output<Scalar> output_map(const State<Scalar>& x, const Input<Scalar>& u,
                          const Parameters<Scalar>& p) {
  Output<Scalar> y;
  y(output::xt) = x(state::xt);
  y(output::yt) = x(state::yt);
  y(output::xi) = x(state::xi);
  y(output::yi) = x(state::yi);
  y(output::v) = x(state::v);
  y(output::delta_t) = u(input::delta_t);
  y(output::delta_i) = u(input::delta_i);
  y(output::hp) = u(input::hp);
  y(output::beta) = p(param::beta);
  return y;
}

/// Traction fixed at mu = kappa = eta = 1, as the EKF and the paper's LMPC assume.
inline ParameterVector full_traction(double beta_rad) {
  ParameterVector p;
  p << 1.0, 1.0, 1.0, beta_rad;
  return p;
}

}  // namespace furrow::model
