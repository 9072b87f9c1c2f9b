// The linear model reproduces eq. (1)'s z-trajectory when the nonlinear model is driven
// through the inverse input transform -- exactly for the tractor, up to the small-angle
// error cos(eta delta^i + beta) ~ 1 for the trailer.
//
// Method: a nominal input profile u(t) drives eq. (1) to x_nom(t); u_z,k = virtual_input(x_nom,
// u) is held over each 10 ms step and drives the linear model (exact discretisation). A second
// run of eq. (1) is fed u = to_actuator_input(u_z,k, x) evaluated at every RK4 stage's own
// state (the linearising feedback acting continuously). Its z = T_x(x) is compared with the
// linear model's.

#include <gtest/gtest.h>

#include <cmath>

#include "furrow/lmpc/input_transform.hpp"
#include "furrow/lmpc/linear_model.hpp"
#include "furrow/lmpc/state_transform.hpp"
#include "furrow/model/adaptive_kinematic_model.hpp"

namespace furrow::lmpc {
namespace {

namespace fm = furrow::model;

const fm::VehicleConstants kVehicle{};
constexpr double kStepS = 0.01;
constexpr int kSteps = 1000;  // 10 s.

template <class Rate>
fm::StateVector rk4(const fm::StateVector& x, double h, Rate rate) {
  const fm::StateVector k1 = rate(x);
  const fm::StateVector k2 = rate(x + 0.5 * h * k1);
  const fm::StateVector k3 = rate(x + 0.5 * h * k2);
  const fm::StateVector k4 = rate(x + h * k3);
  return x + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

struct Errors {
  double tractor_m = 0.0;  ///< Max |(z1, z2)| difference over the run.
  double trailer_m = 0.0;  ///< Max |(z5, z6)| difference.
};

/// Runs the comparison with trailer angle a(t) = delta^i(t) + beta = trailer_angle_rad
/// + 0.03 sin(0.5 t).
Errors compare(double beta_rad, double trailer_angle_rad) {
  fm::ParameterVector p = fm::full_traction(beta_rad);
  const DiscreteLinearModel linear = discretise_exactly(kVehicle.speed_time_constant_s, kStepS);
  fm::StateVector x_nom;
  x_nom << 0.0, 0.0, 0.2, -2.4 * std::cos(0.2), -2.4 * std::sin(0.2), 0.2, 1.0;
  fm::StateVector x = x_nom;
  LinearState z_linear = to_linear_state<double>(x_nom, 1.0);
  Errors errors;
  for (int k = 0; k < kSteps; ++k) {
    const double t = k * kStepS;
    fm::InputVector u;
    u << 0.25 * std::sin(0.4 * t), trailer_angle_rad - beta_rad + 0.03 * std::sin(0.5 * t), 62.5;
    const VirtualInput u_z = virtual_input(x_nom, u, beta_rad, {}, kVehicle);
    x_nom = rk4(x_nom, kStepS, [&](const fm::StateVector& s) {
      return fm::derivative<double>(s, u, p, kVehicle);
    });
    x = rk4(x, kStepS, [&](const fm::StateVector& s) {
      const ActuatorInput a =
          to_actuator_input(u_z, s, beta_rad, {}, kVehicle, ActuatorBounds{}, 0.01, {0.0, 0.0});
      return fm::derivative<double>(s, a.input, p, kVehicle);
    });
    z_linear = linear.A * z_linear + linear.B * u_z;
    const LinearState z = to_linear_state<double>(x, 1.0);
    errors.tractor_m = std::max(errors.tractor_m,
                                std::hypot(z(z::xt) - z_linear(z::xt), z(z::yt) - z_linear(z::yt)));
    errors.trailer_m = std::max(errors.trailer_m,
                                std::hypot(z(z::xi) - z_linear(z::xi), z(z::yi) - z_linear(z::yi)));
  }
  return errors;
}

TEST(Linearisation, LinearModelReproducesTheNonlinearTrajectoryWhenTheTrailerAngleIsSmall) {
  // a <= 0.03 rad: the trailer's yaw-rate error is (v/L^i) c (1 - cos a) with
  // c = (L^d/L^t) tan(delta^t) <= 0.2, i.e. <= 7e-5 rad/s; over 10 s at 1 m/s that moves the
  // trailer by <= 0.5 * 7e-5 * 10^2 = 3.5 mm. Tolerance 1 cm. The tractor is exactly linear:
  // what is left is RK4's and the held u_z's O(h^2) error, far below 1 mm.
  const Errors errors = compare(0.0, 0.0);
  std::printf("small: tractor %.3g m, trailer %.3g m\n", errors.tractor_m, errors.trailer_m);
  EXPECT_LT(errors.tractor_m, 1e-3);
  EXPECT_LT(errors.trailer_m, 0.01);
}

TEST(Linearisation, TrailerDriftsFromTheLinearModelWhenTheTrailerAngleIsLarge) {
  // a ~ 0.5 rad (beta = 0.3, delta^i = 0.2): yaw-rate error up to (1/1.3) 0.2 (1 - cos 0.5)
  // = 0.019 rad/s, with the sign of delta^t (0.25 sin(0.4 t)), so it accumulates over the
  // first half period: the trailer ends ~11 cm off the linear model's prediction (300 times
  // the small-angle case), while the tractor still follows it exactly.
  const Errors errors = compare(0.3, 0.5);
  std::printf("large: tractor %.3g m, trailer %.3g m\n", errors.tractor_m, errors.trailer_m);
  EXPECT_LT(errors.tractor_m, 1e-3);
  EXPECT_GT(errors.trailer_m, 0.05);
}

}  // namespace
}  // namespace furrow::lmpc
