// The ISL transforms: the state map's round trip, the forward input map against the time
// derivative of T_x along eq. (1) (AutoDiff), and the inverse input map as the consistent
// partner of both -- where the printed formulas of the paper are not (docs/lmpc.md).

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <unsupported/Eigen/AutoDiff>

#include "furrow/lmpc/input_transform.hpp"
#include "furrow/lmpc/linear_model.hpp"
#include "furrow/lmpc/state_transform.hpp"
#include "furrow/model/adaptive_kinematic_model.hpp"

namespace furrow::lmpc {
namespace {

namespace fm = furrow::model;
using Dual = Eigen::AutoDiffScalar<Eigen::Matrix<double, fm::kStateSize, 1>>;

const fm::VehicleConstants kVehicle{};
constexpr double kHugeSteering = 10.0;  // No clamping in round-trip checks.
const ActuatorBounds kUnbounded{kHugeSteering, kHugeSteering, -1e9, 1e9};

fm::StateVector state(double psit, double psii, double v) {
  fm::StateVector x;
  x << 3.0, -2.0, psit, 1.0, -1.5, psii, v;
  return x;
}

fm::InputVector input(double delta_t, double delta_i, double hp) {
  fm::InputVector u;
  u << delta_t, delta_i, hp;
  return u;
}

/// zdot = dT_x/dx f(x, u, p), by AutoDiff through to_linear_state.
LinearState linear_state_rate(const fm::StateVector& x, const fm::InputVector& u, double beta,
                              const Traction& t) {
  fm::ParameterVector p;
  p << t.mu, t.kappa, t.eta, beta;
  fm::State<Dual> xd;
  for (int i = 0; i < fm::kStateSize; ++i) xd(i) = Dual(x(i), fm::kStateSize, i);
  const Eigen::Matrix<Dual, kLinearStateSize, 1> zd = to_linear_state<Dual>(xd, t.mu);
  Eigen::Matrix<double, kLinearStateSize, fm::kStateSize> jacobian;
  for (int i = 0; i < kLinearStateSize; ++i) jacobian.row(i) = zd(i).derivatives().transpose();
  return jacobian * fm::derivative<double>(x, u, p, kVehicle);
}

TEST(StateTransform, RoundTripRecoversTheStateWheneverTheVehicleMoves) {
  for (const double v : {0.05, 1.0, 2.0}) {
    for (const double psit : {-3.0, -0.4, 0.0, 1.2, 3.1}) {
      const fm::StateVector x = state(psit, psit - 0.3, v);
      for (const double mu : {1.0, 0.8}) {
        const fm::StateVector back = from_linear_state(to_linear_state<double>(x, mu), mu);
        // Yaws come back wrapped to (-pi, pi]; atan2/hypot are exact to a few ulp.
        fm::StateVector expected = x;
        expected(fm::state::psii) = std::remainder(x(fm::state::psii), 2 * M_PI);
        EXPECT_LT((back - expected).cwiseAbs().maxCoeff(), 1e-14) << "v " << v << " psi " << psit;
      }
    }
  }
}

TEST(StateTransform, BothBodiesMoveAtTheSameSpeedInZ) {
  const LinearState s = to_linear_state<double>(state(0.7, -0.2, 1.3), 0.8);
  EXPECT_NEAR(std::hypot(s(z::vxt), s(z::vyt)), 0.8 * 1.3, 1e-15);
  EXPECT_NEAR(std::hypot(s(z::vxi), s(z::vyi)), 0.8 * 1.3, 1e-15);
}

TEST(InputTransform, ForwardMapIsTheRateOfZAlongEquationOneMinusTheDrag) {
  // zdot = A z + B u_z holds for every state and input: the model is exactly linear in u_z.
  const ContinuousLinearModel model = continuous_linear_model(kVehicle.speed_time_constant_s);
  for (const Traction t : {Traction{}, Traction{0.8, 0.7, 0.7}}) {
    for (const double beta : {-0.2, 0.0, 0.3}) {
      const fm::StateVector x = state(0.9, 0.4, 1.1);
      const fm::InputVector u = input(0.3, -0.2, 55.0);
      const LinearState rate = linear_state_rate(x, u, beta, t);
      const VirtualInput u_z = virtual_input(x, u, beta, t, kVehicle);
      const LinearState linear_rate = model.A * to_linear_state<double>(x, t.mu) + model.B * u_z;
      EXPECT_LT((rate - linear_rate).cwiseAbs().maxCoeff(), 1e-14);
    }
  }
}

TEST(InputTransform, InverseRecoversTractorSteeringAndHydrostatExactly) {
  for (const Traction t : {Traction{}, Traction{0.8, 0.7, 0.6}}) {
    for (const double psit : {-2.5, 0.0, 0.8}) {
      const fm::StateVector x = state(psit, psit + 0.1, 1.2);
      const fm::InputVector u = input(-0.35, 0.1, 72.0);
      const ActuatorInput back = to_actuator_input(virtual_input(x, u, -0.1, t, kVehicle), x, -0.1,
                                                   t, kVehicle, kUnbounded, 0.1, {0.0, 0.0});
      EXPECT_NEAR(back.input(fm::input::delta_t), u(fm::input::delta_t), 1e-13);
      EXPECT_NEAR(back.input(fm::input::hp), u(fm::input::hp), 1e-11);
      EXPECT_FALSE(back.steering_held);
    }
  }
}

TEST(InputTransform, InverseRecoversTrailerSteeringUpToTheSmallAngleError) {
  // The inverse assumes cos(eta delta^i + beta) = 1. The forward map's trailer term is
  // sin(a) + c cos(a) with c = (L^d/L^t) tan(kappa delta^t), the inverse solves sin(a') + c = s,
  // so sin(a') - sin(a) = -c (1 - cos a): exact at a = 0, ~c a^2/2 for small a.
  const fm::StateVector x = state(0.4, 0.1, 1.0);
  const double delta_t = 0.3;
  const double c = kVehicle.hitch_offset_m / kVehicle.tractor_wheelbase_m * std::tan(delta_t);
  for (const double a : {0.0, 0.05, 0.5}) {
    const double beta = 0.1;
    const double delta_i = a - beta;
    const fm::InputVector u = input(delta_t, delta_i, 60.0);
    const ActuatorInput back = to_actuator_input(virtual_input(x, u, beta, {}, kVehicle), x, beta,
                                                 {}, kVehicle, kUnbounded, 0.1, {0.0, 0.0});
    const double predicted = std::asin(std::sin(a) - c * (1.0 - std::cos(a))) - beta;
    EXPECT_NEAR(back.input(fm::input::delta_i), predicted, 1e-13) << "a " << a;
    const double error = std::abs(back.input(fm::input::delta_i) - delta_i);
    if (a == 0.0) {
      EXPECT_LT(error, 1e-13);
    }
    if (a == 0.05) {
      EXPECT_LT(error, 4e-4);  // c a^2 / 2 = 3.0e-4 rad.
    }
    if (a == 0.5) {
      EXPECT_GT(error, 0.03);  // ~0.034 rad: the approximation's price.
    }
  }
}

TEST(InputTransform, PapersPrintedHydrostatFormulaCountsTheDragTwice) {
  // Printed: HP = tau/K (u_z1 cos + u_z2 sin + v/tau). The linear model already carries
  // -z3/tau, so the printed formula commands v/K % more than the state needs: at v = 1 m/s,
  // K = 0.016 that is 62.5 % -- not a rounding matter.
  const fm::StateVector x = state(0.6, 0.5, 1.0);
  const fm::InputVector u = input(0.1, 0.0, 40.0);
  const VirtualInput u_z = virtual_input(x, u, 0.0, {}, kVehicle);
  const double tau = kVehicle.speed_time_constant_s;
  const double k = kVehicle.hydrostat_gain_mps_per_pct;
  const double psit = x(fm::state::psit);
  const double printed =
      tau / k * (u_z(0) * std::cos(psit) + u_z(1) * std::sin(psit) + x(fm::state::v) / tau);
  EXPECT_NEAR(printed - u(fm::input::hp), 62.5, 1e-9);
  const ActuatorInput ours =
      to_actuator_input(u_z, x, 0.0, {}, kVehicle, kUnbounded, 0.1, {0.0, 0.0});
  EXPECT_NEAR(ours.input(fm::input::hp), 40.0, 1e-11);
}

TEST(InputTransform, PapersPrintedTrailerTermHasTheWrongUnits) {
  // Printed: ... - (L^d/L^t)(-u_z1 sin + u_z2 cos), in m/s^2 inside an arcsine. The consistent
  // term is (L^d/L^t) tan(delta^t) = L^d (-u_z1 sin + u_z2 cos)/v^2. They agree only when
  // v^2 = L^t m^2/s^2 (v = 1.18 m/s here); at v = 1.6 m/s the printed one misses delta^i.
  const double v = 1.6;
  const double beta = 0.05;
  const fm::StateVector x = state(0.3, 0.3 - 0.05, v);
  const fm::InputVector u = input(0.25, -beta, 50.0);  // a = eta delta^i + beta = 0: exact case.
  const VirtualInput u_z = virtual_input(x, u, beta, {}, kVehicle);
  const double st = std::sin(x(fm::state::psit)), ct = std::cos(x(fm::state::psit));
  const double si = std::sin(x(fm::state::psii)), ci = std::cos(x(fm::state::psii));
  const double trailer_part = kVehicle.trailer_length_m * (-u_z(2) * si + u_z(3) * ci) / (v * v);
  const double printed =
      std::asin(trailer_part - kVehicle.hitch_offset_m / kVehicle.tractor_wheelbase_m *
                                   (-u_z(0) * st + u_z(1) * ct)) -
      beta;
  const ActuatorInput ours =
      to_actuator_input(u_z, x, beta, {}, kVehicle, kUnbounded, 0.1, {0.0, 0.0});
  EXPECT_NEAR(ours.input(fm::input::delta_i), u(fm::input::delta_i), 1e-13);
  EXPECT_GT(std::abs(printed - u(fm::input::delta_i)), 0.1);
}

TEST(InputTransform, BelowTheMinimumSteeringSpeedSteeringIsHeldAndHydrostatFollows) {
  // At v = 0 the steering inversion divides by zero; the rule holds the previous angles.
  const fm::StateVector x = state(0.5, 0.5, 0.0);
  VirtualInput u_z;
  u_z << 0.3 * std::cos(0.5), 0.3 * std::sin(0.5), 0.0, 0.0;  // 0.3 m/s^2 along the heading.
  const ActuatorInput out =
      to_actuator_input(u_z, x, 0.0, {}, kVehicle, ActuatorBounds{}, 0.1, {0.2, -1.0});
  ASSERT_TRUE(out.input.allFinite());
  EXPECT_TRUE(out.steering_held);
  EXPECT_DOUBLE_EQ(out.input(fm::input::delta_t), 0.2);
  // Held angles are clamped to the bounds too: -1 rad -> -25 deg.
  EXPECT_DOUBLE_EQ(out.input(fm::input::delta_i), -25.0 * M_PI / 180.0);
  // HP = tau / K * 0.3 = 38.4375 %.
  EXPECT_NEAR(out.input(fm::input::hp), 2.05 / 0.016 * 0.3, 1e-12);
  EXPECT_FALSE(out.clamped_hp);
}

TEST(InputTransform, ClampsToActuatorBoundsAndSaysWhich) {
  const fm::StateVector x = state(0.0, 0.0, 0.5);
  VirtualInput u_z;
  u_z << -1.0, 5.0, 0.0, -5.0;  // Braking (HP < 0), hard left, trailer asin argument < -1.
  const ActuatorInput out =
      to_actuator_input(u_z, x, 0.0, {}, kVehicle, ActuatorBounds{}, 0.1, {0.0, 0.0});
  ASSERT_TRUE(out.input.allFinite());
  EXPECT_TRUE(out.clamped_delta_t);
  EXPECT_TRUE(out.clamped_delta_i);
  EXPECT_TRUE(out.clamped_hp);
  EXPECT_DOUBLE_EQ(out.input(fm::input::delta_t), 35.0 * M_PI / 180.0);
  EXPECT_DOUBLE_EQ(out.input(fm::input::delta_i), -25.0 * M_PI / 180.0);
  EXPECT_DOUBLE_EQ(out.input(fm::input::hp), 0.0);
}

TEST(InputTransform, WheelHeadingSteeringRecoversTheSteeringStepThatTurnsTheWheel) {
  // The trailer wheel heads along psi^i = psi^L - delta^i, psi^L the hitch link's yaw, so a
  // steering step from delta0 to delta1 over one period T turns the wheel at
  // psi^L'(delta0) - (delta1 - delta0) / T. Build u_z with that turn rate (perpendicular to the
  // wheel's heading, any longitudinal part) and the inverse must return delta1.
  const Traction traction{0.9, 0.8, 0.85};
  const double period_s = 0.2, beta = 0.12, tractor_steering = -0.2;
  for (double delta0 : {-0.3, 0.0, 0.2}) {
    for (double step : {-0.05, 0.0, 0.08}) {
      const fm::StateVector x = state(0.4, 0.4 - beta - delta0, 1.3);
      fm::ParameterVector p;
      p << traction.mu, traction.kappa, traction.eta, beta;
      const double link_rate = fm::derivative<double>(x, input(tractor_steering, delta0, 0.0), p,
                                                      kVehicle)(fm::state::psii);
      const double turn_rate = link_rate - step / period_s;
      const double w = traction.mu * x(fm::state::v);
      const double heading = x(fm::state::psii), longitudinal = 0.3;
      VirtualInput u_z;
      u_z << 0.1, -0.2, longitudinal * std::cos(heading) - w * turn_rate * std::sin(heading),
          longitudinal * std::sin(heading) + w * turn_rate * std::cos(heading);
      const double delta1 = wheel_heading_trailer_steering(u_z, x, beta, tractor_steering, delta0,
                                                           traction, kVehicle, period_s);
      EXPECT_NEAR(delta1, delta0 + step, 1e-12) << delta0 << " " << step;
    }
  }
}

}  // namespace
}  // namespace furrow::lmpc
