// Contract of core/model: eq. (1) `derivative` and eq. (5) `output_map` of the paper, for double
// and for Eigen::AutoDiffScalar, and the articulation sign convention that makes a towed trailer
// align itself.

#include "furrow/model/adaptive_kinematic_model.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <unsupported/Eigen/AutoDiff>

#include "furrow/model/vehicle_constants.hpp"
#include "furrow/model/vehicle_layout.hpp"

namespace furrow::model {
namespace {

// Hand-computed values below are rounded to 16 significant digits; the double evaluation of the
// same formula differs from them by a few ulp, so 1e-14 (absolute, values are O(1)) is ample.
constexpr double kHandTolerance = 1e-14;

StateVector make_state(double xt, double yt, double psit, double xi, double yi, double psii,
                       double v) {
  StateVector x;
  x << xt, yt, psit, xi, yi, psii, v;
  return x;
}

InputVector make_input(double delta_t, double delta_i, double hp) {
  InputVector u;
  u << delta_t, delta_i, hp;
  return u;
}

ParameterVector make_parameters(double mu, double kappa, double eta, double beta) {
  ParameterVector p;
  p << mu, kappa, eta, beta;
  return p;
}

TEST(AdaptiveKinematicModel, StraightDrivingMovesBothBodiesAlongTheirHeadingsAtGroundSpeed) {
  const VehicleConstants c;  // L^t 1.4, L^i 1.3, L^d 1.1, tau 2.05, K 0.016
  const StateVector x = make_state(1.0, 2.0, 0.3, -1.0, 2.0, 0.3, 1.5);
  const InputVector u = make_input(0.0, 0.0, 50.0);
  const ParameterVector p = make_parameters(0.8, 1.0, 1.0, 0.0);

  const StateVector xdot = derivative(x, u, p, c);
  // Ground speed mu v = 0.8 * 1.5 = 1.2 m/s.
  // xt' = 1.2 cos 0.3 = 1.2 * 0.9553364891256060 = 1.146403786950727
  // yt' = 1.2 sin 0.3 = 1.2 * 0.2955202066613396 = 0.3546242479936075
  EXPECT_NEAR(xdot(state::xt), 1.146403786950727, kHandTolerance);
  EXPECT_NEAR(xdot(state::yt), 0.3546242479936075, kHandTolerance);
  EXPECT_EQ(xdot(state::psit), 0.0);  // tan(kappa * 0) = 0
  // The trailer shares the heading, so its velocity is the same vector.
  EXPECT_NEAR(xdot(state::xi), 1.146403786950727, kHandTolerance);
  EXPECT_NEAR(xdot(state::yi), 0.3546242479936075, kHandTolerance);
  EXPECT_EQ(xdot(state::psii), 0.0);  // sin(0) + L^d/L^t * 0 * cos(0) = 0
  // v' = -v/tau + K/tau HP = (-1.5 + 0.016 * 50) / 2.05 = -0.7 / 2.05 = -0.3414634146341464
  EXPECT_NEAR(xdot(state::v), -0.3414634146341464, kHandTolerance);
}

TEST(AdaptiveKinematicModel, LeftTurnWithReducedSteeringTractionTurnsTractorAndTrailerLeft) {
  const VehicleConstants c;
  const StateVector x = make_state(0.0, 0.0, 0.0, -2.4, 0.0, 0.0, 2.0);
  const InputVector u = make_input(0.2, 0.0, 0.0);
  const ParameterVector p = make_parameters(1.0, 0.5, 1.0, 0.0);

  const StateVector xdot = derivative(x, u, p, c);
  // Effective steering kappa delta^t = 0.5 * 0.2 = 0.1 rad, tan 0.1 = 0.1003346720854506.
  // psit' = mu v tan(0.1) / L^t = 2 * 0.1003346720854506 / 1.4 = 0.1433352458363579 rad/s (> 0:
  // counter-clockwise, a left turn).
  EXPECT_NEAR(xdot(state::psit), 0.1433352458363579, kHandTolerance);
  // psii' = mu v / L^i (sin 0 + L^d/L^t tan(0.1) cos 0)
  //       = 2 / 1.3 * (1.1 / 1.4 * 0.1003346720854506) = 0.1212836695538413 rad/s
  EXPECT_NEAR(xdot(state::psii), 0.1212836695538413, kHandTolerance);
  EXPECT_NEAR(xdot(state::xt), 2.0, kHandTolerance);
  EXPECT_NEAR(xdot(state::yt), 0.0, kHandTolerance);
  // With full steering traction the same input turns harder: tan(0.2) / 1.4 * 2.
  const StateVector full = derivative(x, u, make_parameters(1.0, 1.0, 1.0, 0.0), c);
  EXPECT_NEAR(full(state::psit), 2.0 * std::tan(0.2) / 1.4, kHandTolerance);
  EXPECT_GT(full(state::psit), xdot(state::psit));
}

TEST(AdaptiveKinematicModel,
     TrailerYawRateCombinesDrawbarAngleEffectiveTrailerSteerAndTractorTurn) {
  const VehicleConstants c;
  const StateVector x = make_state(0.0, 0.0, 0.5, -2.0, -1.0, 0.3, 1.0);
  const InputVector u = make_input(0.1, 0.2, 62.5);
  const ParameterVector p = make_parameters(0.9, 1.0, 0.5, 0.1);

  const StateVector xdot = derivative(x, u, p, c);
  // eta delta^i + beta = 0.5 * 0.2 + 0.1 = 0.2 rad; sin 0.2 = 0.1986693307950612,
  // cos 0.2 = 0.9800665778412416; tan(kappa delta^t) = tan 0.1 = 0.1003346720854506.
  // psii' = mu v / L^i (sin 0.2 + L^d/L^t tan 0.1 cos 0.2)
  //       = 0.9 / 1.3 * (0.1986693307950612 + 0.7857142857142857 * 0.1003346720854506 *
  //         0.9800665778412416) = 0.9 / 1.3 * 0.2759322769240410 = 0.1910300378704899 rad/s
  EXPECT_NEAR(xdot(state::psii), 0.1910300378704899, kHandTolerance);
  // Trailer translation follows psi^i = 0.3: 0.9 cos 0.3, 0.9 sin 0.3.
  EXPECT_NEAR(xdot(state::xi), 0.9 * 0.9553364891256060, kHandTolerance);
  EXPECT_NEAR(xdot(state::yi), 0.9 * 0.2955202066613396, kHandTolerance);
}

TEST(AdaptiveKinematicModel, WheelSpeedSettlesAtHydrostatGainTimesPosition) {
  const VehicleConstants c;
  const InputVector u = make_input(0.0, 0.0, 60.0);
  const ParameterVector p = full_traction(0.0);
  // Steady state v = K HP = 0.016 * 60 = 0.96 m/s: v' = (-0.96 + 0.96) / 2.05 = 0.
  const StateVector at_steady = make_state(0, 0, 0, -2.4, 0, 0, 0.96);
  EXPECT_NEAR(derivative(at_steady, u, p, c)(state::v), 0.0, 1e-16);
  // From rest the speed rises at K HP / tau = 0.96 / 2.05 = 0.4682926829268293 m/s^2.
  const StateVector at_rest = make_state(0, 0, 0, -2.4, 0, 0, 0.0);
  EXPECT_NEAR(derivative(at_rest, u, p, c)(state::v), 0.4682926829268293, kHandTolerance);
  // The speed model is independent of slip: mu = 0.3 scales ground speed, not wheel speed.
  EXPECT_NEAR(derivative(at_rest, u, make_parameters(0.3, 1, 1, 0), c)(state::v),
              0.4682926829268293, kHandTolerance);
  // Zero longitudinal traction: the wheels spin, nothing moves or turns.
  const StateVector moving = make_state(0, 0, 0.4, -2.4, 0, 0.1, 1.0);
  const StateVector stuck =
      derivative(moving, make_input(0.3, 0.2, 60.0), make_parameters(0.0, 1, 1, 0.3), c);
  for (int i = 0; i < state::v; ++i) {
    EXPECT_EQ(stuck(i), 0.0) << kStateNames[i];
  }
}

TEST(AdaptiveKinematicModel, OutputMapMeasuresPositionsSpeedInputsAndDrawbarAngle) {
  const StateVector x = make_state(1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0);
  const InputVector u = make_input(0.1, 0.2, 30.0);
  const ParameterVector p = make_parameters(0.9, 0.8, 0.7, 0.05);
  const OutputVector y = output_map(x, u, p);
  // y = (x^t, y^t, x^i, y^i, v, delta^t, delta^i, HP, beta): the yaw angles are not measured.
  OutputVector expected;
  expected << 1.0, 2.0, 4.0, 5.0, 7.0, 0.1, 0.2, 30.0, 0.05;
  EXPECT_EQ(y, expected);
}

// AutoDiff over z = (x, u, p), 14 directions.
constexpr int kDirections = kStateSize + kInputSize + kParameterSize;
using Gradient = Eigen::Matrix<double, kDirections, 1>;
using Dual = Eigen::AutoDiffScalar<Gradient>;

struct Point {
  StateVector x = make_state(3.0, -2.0, 0.7, 1.2, -3.5, 0.4, 1.3);
  InputVector u = make_input(0.25, -0.15, 55.0);
  ParameterVector p = make_parameters(0.85, 0.9, 0.8, 0.3);
};

void seed(const Point& at, State<Dual>& x, Input<Dual>& u, Parameters<Dual>& p) {
  for (int i = 0; i < kStateSize; ++i) {
    x(i) = Dual(at.x(i), kDirections, i);
  }
  for (int i = 0; i < kInputSize; ++i) {
    u(i) = Dual(at.u(i), kDirections, kStateSize + i);
  }
  for (int i = 0; i < kParameterSize; ++i) {
    p(i) = Dual(at.p(i), kDirections, kStateSize + kInputSize + i);
  }
}

// Central difference of f over z = (x, u, p) in direction j.
template <class F>
Eigen::VectorXd central_difference(const Point& at, int j, double h, F f) {
  Point plus = at;
  Point minus = at;
  auto nudge = [j](Point& q, double dz) {
    if (j < kStateSize) {
      q.x(j) += dz;
    } else if (j < kStateSize + kInputSize) {
      q.u(j - kStateSize) += dz;
    } else {
      q.p(j - kStateSize - kInputSize) += dz;
    }
  };
  nudge(plus, h);
  nudge(minus, -h);
  return (f(plus) - f(minus)) / (2.0 * h);
}

TEST(AdaptiveKinematicModel, AutoDiffInstantiationGivesTheSameValuesAndFiniteDifferenceJacobians) {
  const VehicleConstants c;
  const Point at;
  State<Dual> x;
  Input<Dual> u;
  Parameters<Dual> p;
  seed(at, x, u, p);

  const State<Dual> f_dual = derivative(x, u, p, c);
  const StateVector f_double = derivative(at.x, at.u, at.p, c);
  Eigen::Matrix<double, kStateSize, kDirections> jacobian;
  for (int i = 0; i < kStateSize; ++i) {
    // The value path of AutoDiffScalar runs the same double operations.
    EXPECT_DOUBLE_EQ(f_dual(i).value(), f_double(i)) << kStateNames[i];
    jacobian.row(i) = f_dual(i).derivatives().transpose();
  }

  // h = 1e-6: truncation error ~ h^2 |f'''| / 6 < 1e-11 (|f'''| < 10 here), rounding error
  // ~ eps |f| / h < 2.2e-16 * 3 / 1e-6 < 1e-9 (|f| < 3 except v' with |f| < 1). 1e-7 leaves margin
  // while a wrong term (a factor, a sign, a missing chain-rule factor) is off by > 1e-2.
  constexpr double kFdStep = 1e-6;
  constexpr double kFdTolerance = 1e-7;
  for (int j = 0; j < kDirections; ++j) {
    const Eigen::VectorXd fd = central_difference(at, j, kFdStep, [&c](const Point& q) {
      return Eigen::VectorXd(derivative(q.x, q.u, q.p, c));
    });
    for (int i = 0; i < kStateSize; ++i) {
      EXPECT_NEAR(jacobian(i, j), fd(i), kFdTolerance) << "d f_" << kStateNames[i] << " / dz_" << j;
    }
  }
  // Spot-check a few entries by hand: d(xt')/d(v) = mu cos(psi^t) = 0.85 cos 0.7;
  // d(v')/d(HP) = K / tau = 0.016 / 2.05; d(psit')/d(psit) = 0.
  EXPECT_NEAR(jacobian(state::xt, state::v), 0.85 * std::cos(0.7), 1e-15);
  EXPECT_NEAR(jacobian(state::v, kStateSize + input::hp), 0.016 / 2.05, 1e-17);
  EXPECT_EQ(jacobian(state::psit, state::psit), 0.0);
}

TEST(AdaptiveKinematicModel, AutoDiffOutputMapIsASelectionOfStatesInputsAndDrawbarAngle) {
  const Point at;
  State<Dual> x;
  Input<Dual> u;
  Parameters<Dual> p;
  seed(at, x, u, p);
  const Output<Dual> y = output_map(x, u, p);
  // Each output is exactly one entry of z = (x, u, p): its gradient is a unit vector.
  const int source[kOutputSize] = {state::xt,
                                   state::yt,
                                   state::xi,
                                   state::yi,
                                   state::v,
                                   kStateSize + input::delta_t,
                                   kStateSize + input::delta_i,
                                   kStateSize + input::hp,
                                   kStateSize + kInputSize + param::beta};
  const OutputVector y_double = output_map(at.x, at.u, at.p);
  for (int i = 0; i < kOutputSize; ++i) {
    EXPECT_EQ(y(i).value(), y_double(i)) << kOutputNames[i];
    EXPECT_EQ(y(i).derivatives(), Gradient::Unit(source[i])) << kOutputNames[i];
  }
}

// Straight-line towing: delta^t = delta^i = 0, constant speed, and the measured drawbar angle is
// the yaw difference, beta = beta_of(x). RK4 with beta re-evaluated at every stage.
template <class BetaOf>
StateVector tow_straight(StateVector x, double duration_s, BetaOf beta_of) {
  const VehicleConstants c;
  const InputVector u = make_input(0.0, 0.0, x(state::v) / c.hydrostat_gain_mps_per_pct);
  auto f = [&](const StateVector& s) { return derivative(s, u, full_traction(beta_of(s)), c); };
  constexpr double kStepS = 0.01;
  const int steps = static_cast<int>(std::lround(duration_s / kStepS));
  for (int k = 0; k < steps; ++k) {
    const StateVector k1 = f(x);
    const StateVector k2 = f(x + 0.5 * kStepS * k1);
    const StateVector k3 = f(x + 0.5 * kStepS * k2);
    const StateVector k4 = f(x + kStepS * k3);
    x += kStepS / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return x;
}

TEST(AdaptiveKinematicModel, TowedTrailerAlignsBehindTractorUnderTheProjectSignConvention) {
  // beta + delta^i = psi^t - psi^i. On a straight line psi^t is constant and the yaw gap
  // g = psi^t - psi^i obeys g' = -v / L^i sin g, whose solution is
  // tan(g / 2) = tan(g0 / 2) exp(-v t / L^i): the gap decays, whatever its sign.
  constexpr double kSpeedMps = 1.0;
  constexpr double kDurationS = 5.0;
  for (const double gap0 : {0.4, -0.4}) {
    const StateVector start = make_state(0, 0, 0.0, -2.4, 0, -gap0, kSpeedMps);
    const StateVector end = tow_straight(
        start, kDurationS, [](const StateVector& s) { return s(state::psit) - s(state::psii); });
    const double gap = end(state::psit) - end(state::psii);
    const double expected = 2.0 * std::atan(std::tan(gap0 / 2.0) * std::exp(-kDurationS / 1.3));
    // RK4 with h = 0.01 s on a problem with time constant 1.3 s: global error ~ (h/1.3)^4 ~ 4e-9.
    EXPECT_NEAR(gap, expected, 1e-8);
    EXPECT_LT(std::abs(gap), 0.03 * std::abs(gap0));  // exp(-5/1.3) = 0.021
    EXPECT_EQ(end(state::psit), 0.0);
  }
}

TEST(AdaptiveKinematicModel, ThePapersLiteralSignWouldJackknifeATowedTrailer) {
  // The paper's text reads psi^i - psi^t = beta + delta^i; fed into eq. (1) it makes
  // g' = +v / L^i sin g: tan(g / 2) grows as exp(+v t / L^i). This is why the project uses
  // beta + delta^i = psi^t - psi^i instead.
  constexpr double kDurationS = 5.0;
  constexpr double kGap0 = 0.05;
  const StateVector start = make_state(0, 0, 0.0, -2.4, 0, -kGap0, 1.0);
  const StateVector end = tow_straight(
      start, kDurationS, [](const StateVector& s) { return s(state::psii) - s(state::psit); });
  const double gap = end(state::psit) - end(state::psii);
  // 2 atan(tan(0.025) exp(5 / 1.3)) = 1.72 rad: almost a right angle and still growing.
  EXPECT_NEAR(gap, 2.0 * std::atan(std::tan(kGap0 / 2.0) * std::exp(kDurationS / 1.3)), 1e-7);
  EXPECT_GT(gap, 1.5);
}

}  // namespace
}  // namespace furrow::model
