#pragma once
// The ISL's state diffeomorphism z = T_x(x) (paper eq. 16) and its inverse where defined.
// The velocity entries use the ground speed w = mu v, because eq. (1) moves the wheels at mu v:
// then z1' = z3 holds exactly. With mu = 1 (the paper's version) w is the wheel speed v.

#include <Eigen/Core>
#include <cmath>

#include "furrow/lmpc/linear_model.hpp"
#include "furrow/model/vehicle_layout.hpp"

namespace furrow::lmpc {

/// T_x(x) for any scalar (AutoDiff included, so tests can differentiate it).
template <class Scalar>
Eigen::Matrix<Scalar, kLinearStateSize, 1> to_linear_state(const model::State<Scalar>& x,
                                                           double mu) {
  using std::cos;
  using std::sin;
  const Scalar w = mu * x(model::state::v);
  Eigen::Matrix<Scalar, kLinearStateSize, 1> result;
  result(z::xt) = x(model::state::xt);
  result(z::yt) = x(model::state::yt);
  result(z::vxt) = w * cos(x(model::state::psit));
  result(z::vyt) = w * sin(x(model::state::psit));
  result(z::xi) = x(model::state::xi);
  result(z::yi) = x(model::state::yi);
  result(z::vxi) = w * cos(x(model::state::psii));
  result(z::vyi) = w * sin(x(model::state::psii));
  return result;
}

/// T_x^{-1}(z), defined for w > 0: the yaws come from the velocity directions (wrapped to
/// (-pi, pi]), v from the tractor's velocity. z has one entry more than x (both bodies move at
/// w), so the trailer's speed |(z7, z8)| is not used.
model::StateVector from_linear_state(const LinearState& state, double mu) noexcept;

}  // namespace furrow::lmpc
