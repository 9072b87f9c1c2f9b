// The NMHE's default model (drawbar_model = "link_yaw"): eq. (1) with the hitch link's yaw
// psi^L = psi^i + delta^i in the trailer-yaw slot. It must be eq. (1) itself whenever the
// steering is held, put the trailer wheel on the heading psi^L - delta^i, and give AutoDiff
// sensitivities that match central differences.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "furrow/model/vehicle_constants.hpp"
#include "furrow/model/vehicle_layout.hpp"
#include "furrow/ocp/rk4_integrator.hpp"
#include "furrow/ocp/vehicle_kinematics.hpp"

namespace furrow::ocp {
namespace {

namespace st = model::state;
namespace in = model::input;
namespace par = model::param;

struct Point {
  model::State<double> wheel_state;  ///< psi^i: the trailer wheel's heading.
  model::Input<double> input;
  model::Parameters<double> parameters;
};

Point turning_point() {
  Point p;
  p.wheel_state << 3.0, -2.0, 0.7, 1.4, -2.9, 0.45, 1.2;
  p.input << 0.3, -0.2, 60.0;
  p.parameters << 0.85, 0.7, 0.75, 0.0;  // beta is not read by either model below.
  return p;
}

model::State<double> as_link_state(const Point& p) {
  model::State<double> x = p.wheel_state;
  x(st::psii) += p.input(in::delta_i);
  return x;
}

TEST(NmheLinkYawModel, IsEquationOneWithTheHitchAngleFromTheStateWhileTheSteeringIsHeld) {
  const model::VehicleConstants constants;
  const Point p = turning_point();
  const model::State<double> wheel_rate =
      VehicleKinematics{constants, ArticulationSource::state}(p.wheel_state, p.input, p.parameters);
  const model::State<double> link_rate = VehicleKinematics{constants, ArticulationSource::link_yaw}(
      as_link_state(p), p.input, p.parameters);
  // Same positions, speed and tractor yaw; the link turns at eq. (1)'s trailer yaw rate, which
  // for a held delta^i is also the wheel heading's. Both evaluate the same expression.
  EXPECT_LT((link_rate - wheel_rate).cwiseAbs().maxCoeff(), 1e-14) << link_rate.transpose() << "\n"
                                                                   << wheel_rate.transpose();
  // And beta = psi^t - psi^L is the measured articulation: eq. (1) with that parameter.
  model::Parameters<double> measured = p.parameters;
  measured(par::beta) = p.wheel_state(st::psit) - p.wheel_state(st::psii) - p.input(in::delta_i);
  const model::State<double> paper =
      VehicleKinematics{constants, ArticulationSource::parameter}(p.wheel_state, p.input, measured);
  EXPECT_LT((link_rate - paper).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(NmheLinkYawModel, TheTrailerWheelHeadsAlongTheLinkYawMinusItsSteering) {
  const model::VehicleConstants constants;
  Point p = turning_point();
  const double ground_speed = p.parameters(par::mu) * p.wheel_state(st::v);
  for (double steering : {-0.4, 0.0, 0.25}) {
    p.input(in::delta_i) = steering;
    const model::State<double> link = as_link_state(p);
    const model::State<double> rate =
        VehicleKinematics{constants, ArticulationSource::link_yaw}(link, p.input, p.parameters);
    const double heading = link(st::psii) - steering;
    EXPECT_NEAR(rate(st::xi), ground_speed * std::cos(heading), 1e-14) << steering;
    EXPECT_NEAR(rate(st::yi), ground_speed * std::sin(heading), 1e-14) << steering;
  }
}

TEST(NmheLinkYawModel, SensitivitiesEqualCentralDifferences) {
  const model::VehicleConstants constants;
  Rk4Integrator<VehicleKinematics> integrator(
      VehicleKinematics{constants, ArticulationSource::link_yaw}, 0.2, 2,
      ParameterSensitivity::compute);
  const Point p = turning_point();
  const Eigen::VectorXd x = as_link_state(p), u = p.input, theta = p.parameters;
  const int nx = model::kStateSize, nu = model::kInputSize, np = model::kParameterSize;
  Eigen::VectorXd x_next(nx);
  Eigen::MatrixXd A(nx, nx), B(nx, nu), P(nx, np);
  integrator.linearize(x, u, theta, x_next, A, B, P);

  // Central differences: truncation ~h^2 |f'''| and round-off ~eps/h; h = 1e-5 leaves about
  // 1e-9 on derivatives of order one (the hydrostat column is 100x smaller per unit).
  const double h = 1e-5;
  for (int j = 0; j < nx + nu + np; ++j) {
    Eigen::VectorXd xp = x, xm = x, up = u, um = u, pp = theta, pm = theta;
    if (j < nx) {
      xp(j) += h;
      xm(j) -= h;
    } else if (j < nx + nu) {
      up(j - nx) += h;
      um(j - nx) -= h;
    } else {
      pp(j - nx - nu) += h;
      pm(j - nx - nu) -= h;
    }
    Eigen::VectorXd plus(nx), minus(nx);
    integrator.simulate(xp, up, pp, plus);
    integrator.simulate(xm, um, pm, minus);
    const Eigen::VectorXd numeric = (plus - minus) / (2.0 * h);
    const Eigen::VectorXd exact = j < nx ? Eigen::VectorXd(A.col(j))
                                         : (j < nx + nu ? Eigen::VectorXd(B.col(j - nx))
                                                        : Eigen::VectorXd(P.col(j - nx - nu)));
    EXPECT_LT((numeric - exact).cwiseAbs().maxCoeff(), 1e-8) << "direction " << j;
  }
  // beta is taken from the state, so its parameter column is zero.
  EXPECT_EQ(P.col(par::beta).cwiseAbs().maxCoeff(), 0.0);
}

TEST(NmheLinkYawModel, OneRk4StepPerPeriodIsAsGoodAsTheConvergedFlow) {
  // The NMHE's default integration.rk4_steps = 1 (as the NMPC's and the EKF's): at the extreme
  // of the scenario's envelope (2 m/s, both steering angles at their bounds, a hard hitch
  // angle) one RK4 step over 0.2 s must stay within a hundredth of the GNSS noise (0.3 mm
  // against 0.03 m) and 3e-4 rad of 64 steps. Measured: 5.8e-5 m, 5.4e-5 rad, 3e-8 m/s.
  const model::VehicleConstants constants;
  const VehicleKinematics kinematics{constants, ArticulationSource::link_yaw};
  Rk4Integrator<VehicleKinematics> one(kinematics, 0.2, 1), converged(kinematics, 0.2, 64);
  Eigen::VectorXd x(model::kStateSize), u(model::kInputSize), p(model::kParameterSize);
  x << 0.0, 0.0, 0.3, -2.0, -0.4, 0.9, 2.0;
  u << 0.61, -0.436, 100.0;
  p << 1.0, 1.0, 1.0, 0.0;
  Eigen::VectorXd a(model::kStateSize), b(model::kStateSize);
  one.simulate(x, u, p, a);
  converged.simulate(x, u, p, b);
  const Eigen::VectorXd gap = (a - b).cwiseAbs();
  std::printf("one RK4 step against 64: %s\n",
              (std::ostringstream{} << gap.transpose()).str().c_str());
  EXPECT_LT(std::max({gap(st::xt), gap(st::yt), gap(st::xi), gap(st::yi)}), 3e-4)
      << gap.transpose();
  EXPECT_LT(std::max(gap(st::psit), gap(st::psii)), 3e-4) << gap.transpose();
  EXPECT_LT(gap(st::v), 1e-6);
}

}  // namespace
}  // namespace furrow::ocp
