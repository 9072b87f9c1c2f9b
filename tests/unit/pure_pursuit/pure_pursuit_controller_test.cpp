// PurePursuitController: closed loop on a kinematic vehicle, actuator bounds, failure paths.
//
// The plant: the tractor pose and wheel speed follow the paper's eq. (1)
// (furrow::model::derivative, full traction). The drawbar and trailer follow the no-slip
// constraint of the trailer wheel, derived here because eq. (1) treats beta as a measured
// parameter and so cannot tell how delta_i moves the trailer:
//   wheel w = RJ1 - L^d e(psi_d) - L^i e(psi_i),  psi_i = psi_d - delta_i,  w' . n(psi_i) = 0
//   =>  psi_d' = (v sin(beta + delta_i) + L^i delta_i') / (L^i + L^d cos delta_i),
// with beta = psi_t - psi_d. The trailer joint follows its command with a 0.3 s lag.
#include "pure_pursuit_controller.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "furrow/model/adaptive_kinematic_model.hpp"
#include "furrow/runtime/parameter_checks.hpp"
#include "test_references.hpp"

namespace pure_pursuit {
namespace {

namespace fr = furrow::runtime;
namespace fm = furrow::model;

// The test's vehicle below integrates the drawbar layout's equations (docs/sim.md).
const fm::VehicleConstants kDrawbar{.hitch_layout = fm::HitchLayout::drawbar};
using testing::CircleReference;
using testing::StraightReference;

constexpr double kPeriodS = 0.2;
constexpr double kTrailerJointLagS = 0.3;

/// Tractor pose and speed from eq. (1); drawbar yaw and trailer joint from the constraint.
struct Plant {
  fm::VehicleConstants c = kDrawbar;
  double xt = 0, yt = 0, psit = 0, v = 0;
  double psid = 0, delta_i = 0;

  fm::StateVector model_state() const {
    const double psii = psid - delta_i;
    fm::StateVector x;
    x << xt, yt, psit, xt - c.hitch_offset_m * std::cos(psid) - c.trailer_length_m * std::cos(psii),
        yt - c.hitch_offset_m * std::sin(psid) - c.trailer_length_m * std::sin(psii), psii, v;
    return x;
  }

  /// Advances one control period under u, with 20 explicit Euler substeps for the trailer
  /// (its time scale is (L^i + L^d) / v = 2.4 s, so 10 ms steps resolve it) and RK4 for eq. (1).
  void step(const fm::InputVector& u) {
    const int substeps = 20;
    const double dt = kPeriodS / substeps;
    for (int k = 0; k < substeps; ++k) {
      fm::StateVector x = model_state();
      const fm::ParameterVector p = fm::full_traction(psit - psid);
      const fm::StateVector k1 = fm::derivative<double>(x, u, p, c);
      const fm::StateVector k2 = fm::derivative<double>(x + 0.5 * dt * k1, u, p, c);
      const fm::StateVector k3 = fm::derivative<double>(x + 0.5 * dt * k2, u, p, c);
      const fm::StateVector k4 = fm::derivative<double>(x + dt * k3, u, p, c);
      x += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);

      const double delta_i_rate = (u(fm::input::delta_i) - delta_i) / kTrailerJointLagS;
      const double beta = psit - psid;
      const double psid_rate = (v * std::sin(beta + delta_i) + c.trailer_length_m * delta_i_rate) /
                               (c.trailer_length_m + c.hitch_offset_m * std::cos(delta_i));
      psid += dt * psid_rate;
      delta_i += dt * delta_i_rate;
      xt = x(fm::state::xt);
      yt = x(fm::state::yt);
      psit = x(fm::state::psit);
      v = x(fm::state::v);
    }
  }
};

struct LoopErrors {
  double max_tractor_cross_track_m = 0.0;  ///< Over the assessed window.
  double max_trailer_cross_track_m = 0.0;
  double max_along_track_lag_m = 0.0;
  bool all_within_bounds = true;
  bool all_ok = true;
};

/// Runs the controller on the plant for duration_s; errors taken over [assess_from_s, end].
LoopErrors run_closed_loop(
    const furrow::reference::Reference& reference, Plant plant, double duration_s,
    double assess_from_s,
    const fr::ParameterSet& parameters = fr::defaults(PurePursuitController::schema())) {
  PurePursuitController controller;
  fr::PluginContext context;
  context.vehicle = kDrawbar;
  context.period_s = kPeriodS;
  context.reference = &reference;
  EXPECT_TRUE(controller.configure(parameters, context));
  EXPECT_TRUE(controller.activate());
  const ReferencePath tractor_path(kTractor, 5.0, 0.01);
  const ReferencePath trailer_path(kTrailer, 5.0, 0.01);

  LoopErrors errors;
  fr::Command previous;
  for (double t = 0.0; t < duration_s; t += kPeriodS) {
    fr::Estimate estimate;
    estimate.time_s = t;
    estimate.state = plant.model_state();
    estimate.parameters = fm::full_traction(plant.psit - plant.psid);
    fr::Command command;
    const fr::TickStatus status =
        controller.feedback({t, &estimate, &reference, &previous}, command);
    errors.all_ok = errors.all_ok && status.code == fr::TickCode::ok;
    const fm::InputVector& u = command.input;
    errors.all_within_bounds = errors.all_within_bounds && u.allFinite() &&
                               std::abs(u(fm::input::delta_t)) <= kMaxTractorSteerRad &&
                               std::abs(u(fm::input::delta_i)) <= kMaxTrailerSteerRad &&
                               u(fm::input::hp) >= kMinHydrostatPct &&
                               u(fm::input::hp) <= kMaxHydrostatPct;
    if (t >= assess_from_s) {
      const fm::StateVector x = plant.model_state();
      const Eigen::Vector2d tractor(x(fm::state::xt), x(fm::state::yt));
      const Eigen::Vector2d trailer(x(fm::state::xi), x(fm::state::yi));
      errors.max_tractor_cross_track_m =
          std::max(errors.max_tractor_cross_track_m,
                   std::abs(cross_track_m(tractor_path.closest(reference, tractor, t), tractor)));
      errors.max_trailer_cross_track_m =
          std::max(errors.max_trailer_cross_track_m,
                   std::abs(cross_track_m(trailer_path.closest(reference, trailer, t), trailer)));
      errors.max_along_track_lag_m =
          std::max(errors.max_along_track_lag_m,
                   std::abs(along_track_lag_m(tractor_path.at(reference, t), tractor)));
    }
    plant.step(u);
    previous = command;
  }
  return errors;
}

TEST(PurePursuitController, ConvergesOntoAStraightFromAnOffsetStandingStart) {
  const StraightReference line(1.0, 200.0, kDrawbar);
  Plant plant;  // At rest, 1 m left of the line, 0.2 rad off its heading, trailer aligned.
  plant.yt = 1.0;
  plant.psit = 0.2;
  plant.psid = 0.2;
  const LoopErrors errors = run_closed_loop(line, plant, 90.0, 60.0);
  // Linearised pure pursuit decays like exp(-s / L) per metre s (L = 1.5 m look-ahead);
  // after ~35 m that leaves < 1e-9 of the initial 1 m, so 1 mm bounds numerical noise.
  EXPECT_LT(errors.max_tractor_cross_track_m, 1e-3);
  // The trailer's offset decays with distance constant (L^i + L^d) / (1 + k L^d) ~ 1.1 m.
  EXPECT_LT(errors.max_trailer_cross_track_m, 1e-3);
  // Starting from rest the tractor falls ~1.5 m behind; the PI makes it up. The slowest pole
  // of tau s^3 + s^2 + kp s + ki (tau = 2.05 s, kp = 0.5, ki = 0.02) is near -ki / kp
  // = -0.04 1/s; what the integral gathered has decayed below 2 cm after 60 s.
  EXPECT_LT(errors.max_along_track_lag_m, 0.02);
  EXPECT_TRUE(errors.all_within_bounds);
  EXPECT_TRUE(errors.all_ok);
}

TEST(PurePursuitController, HoldsACircleOfSixMetres) {
  const double radius_m = 6.0;
  const CircleReference circle(radius_m, 1.0, 200.0, kDrawbar);
  Plant plant;  // 0.5 m outside the circle, at reference speed, drawbar trailing straight.
  plant.yt = -0.5;
  plant.v = 1.0;
  const LoopErrors errors = run_closed_loop(circle, plant, 80.0, 50.0);
  // On a circle pure pursuit's steady state is exact (the arc through the goal is the path);
  // what remains comes from holding delta_t for 0.2 s and from 0.05 s search samples
  // (measured 1.5e-5 m). 1 mm leaves margin and still catches a sign or gain error.
  EXPECT_LT(errors.max_tractor_cross_track_m, 1e-3);
  EXPECT_LT(errors.max_trailer_cross_track_m, 1e-3);
  // Starting at reference speed the lag never builds up (measured 0.9 mm).
  EXPECT_LT(errors.max_along_track_lag_m, 0.01);
  EXPECT_TRUE(errors.all_within_bounds);
  EXPECT_TRUE(errors.all_ok);
}

TEST(PurePursuitController, KeepsEveryCommandWithinTheActuatorBoundsFarFromThePath) {
  // Facing backwards 4 m off the line: full steering lock and zero or full hydrostat at times.
  const StraightReference line(1.0, 200.0, kDrawbar);
  Plant plant;
  plant.yt = -4.0;
  plant.psit = std::numbers::pi - 0.3;
  plant.psid = plant.psit;
  const LoopErrors errors = run_closed_loop(line, plant, 80.0, 70.0);
  EXPECT_TRUE(errors.all_within_bounds);
  EXPECT_LT(errors.max_tractor_cross_track_m, 0.05);  // It still gets there.
}

TEST(PurePursuitController, PullsAnOffsetTrailerBackFasterThanTowingAlone) {
  // Tractor on the line at speed; drawbar swung 0.3 rad so the trailer wheel starts
  // 2.4 sin(0.3) = 0.71 m right of its path. Towing alone (gain 0) halves the drawbar angle
  // about every 1.7 m (tan(beta/2) ~ exp(-s / 2.4)); the trailer law adds up to
  // L^d sin(25 deg) = 0.46 m of push, so after 4 m it must have removed clearly more.
  const StraightReference line(1.0, 200.0, kDrawbar);
  Plant plant;
  plant.xt = 0.0;
  plant.v = 1.0;
  plant.psid = 0.3;
  fr::ParameterSet towed = fr::defaults(PurePursuitController::schema());
  towed.set("trailer_cross_track_gain_rad_per_m", 0.0);
  const LoopErrors towing = run_closed_loop(line, plant, 5.0, 4.0, towed);
  const LoopErrors steering = run_closed_loop(line, plant, 5.0, 4.0);
  EXPECT_LT(steering.max_trailer_cross_track_m, 0.5 * towing.max_trailer_cross_track_m);
  EXPECT_TRUE(steering.all_within_bounds);
}

TEST(PurePursuitController, SteersTheTrailerRightWhenTheHitchGeometryPutsItLeftOfItsPath) {
  const StraightReference line(1.0, 200.0, kDrawbar);
  PurePursuitController controller;
  fr::PluginContext context;
  context.vehicle = kDrawbar;
  context.reference = &line;
  ASSERT_TRUE(controller.configure(fr::defaults(PurePursuitController::schema()), context));
  fr::Estimate estimate;
  estimate.state = line.at(10.0).state;
  estimate.state(fm::state::yi) = -3.0;  // Ignored by the default hitch_geometry source.
  // Tractor on the line heading +x; drawbar and trailer yawed by -beta: the wheel sits
  // (L^d + L^i) sin(beta) = 0.1 m to the left.
  estimate.parameters = fm::full_traction(std::asin(0.1 / 2.4));
  fr::Command command;
  ASSERT_TRUE(controller.feedback({10.0, &estimate, &line, nullptr}, command).usable());
  // delta_i = k e with the default k = 1 rad/m and e = +0.1 m (left); 1e-9 covers rounding.
  EXPECT_NEAR(command.input(fm::input::delta_i), 0.1, 1e-9);
  EXPECT_NEAR(command.input(fm::input::delta_t), 0.0, 1e-9);
}

TEST(PurePursuitController, SteersTheTrailerFromTheEstimatedTrailerPositionWhenAsked) {
  const StraightReference line(1.0, 200.0, kDrawbar);
  PurePursuitController controller;
  fr::PluginContext context;
  context.vehicle = kDrawbar;
  context.reference = &line;
  fr::ParameterSet parameters = fr::defaults(PurePursuitController::schema());
  parameters.set("trailer_position", std::string("estimate"));
  ASSERT_TRUE(controller.configure(parameters, context));
  fr::Estimate estimate;
  estimate.state = line.at(10.0).state;
  estimate.state(fm::state::yi) = 0.1;
  estimate.parameters = fm::full_traction(0.0);
  fr::Command command;
  ASSERT_TRUE(controller.feedback({10.0, &estimate, &line, nullptr}, command).usable());
  EXPECT_NEAR(command.input(fm::input::delta_i), 0.1, 1e-9);

  // 2 m right of the path asks for -2 rad: saturated at -25 deg.
  estimate.state(fm::state::yi) = -2.0;
  ASSERT_TRUE(controller.feedback({10.0, &estimate, &line, nullptr}, command).usable());
  EXPECT_DOUBLE_EQ(command.input(fm::input::delta_i), -kMaxTrailerSteerRad);
}

TEST(PurePursuitController, FailsWithoutANaNWhenTheEstimateIsNotFinite) {
  const StraightReference line(1.0, 200.0, kDrawbar);
  PurePursuitController controller;
  fr::PluginContext context;
  context.vehicle = kDrawbar;
  context.reference = &line;
  ASSERT_TRUE(controller.configure(fr::defaults(PurePursuitController::schema()), context));
  fr::Estimate estimate;
  estimate.state = line.at(5.0).state;
  estimate.parameters = fm::full_traction(0.0);
  estimate.state(fm::state::psit) = std::numeric_limits<double>::quiet_NaN();
  fr::Command previous;
  previous.input << 0.8, 0.1, 40.0;  // Steering beyond the 35 deg bound must not be echoed.
  fr::Command command;
  const fr::TickStatus status = controller.feedback({5.0, &estimate, &line, &previous}, command);
  EXPECT_EQ(status.code, fr::TickCode::failed);
  EXPECT_EQ(status.message, "pure_pursuit: non-finite estimate");
  ASSERT_TRUE(command.input.allFinite());
  EXPECT_DOUBLE_EQ(command.input(fm::input::delta_t), kMaxTractorSteerRad);
  EXPECT_DOUBLE_EQ(command.input(fm::input::delta_i), 0.1);
  EXPECT_DOUBLE_EQ(command.input(fm::input::hp), 0.0);

  // A NaN in the previous command too: everything goes to zero.
  estimate.parameters(fm::param::beta) = std::numeric_limits<double>::infinity();
  estimate.state(fm::state::psit) = 0.0;
  previous.input(fm::input::delta_i) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(controller.feedback({5.0, &estimate, &line, &previous}, command).code,
            fr::TickCode::failed);
  EXPECT_TRUE(command.input.isZero());
}

TEST(PurePursuitController, FailsWhenThereIsNoReference) {
  PurePursuitController controller;
  ASSERT_TRUE(controller.configure(fr::defaults(PurePursuitController::schema()), {}));
  fr::Estimate estimate;
  fr::Command command;
  const fr::TickStatus status = controller.feedback({0.0, &estimate, nullptr, nullptr}, command);
  EXPECT_EQ(status.code, fr::TickCode::failed);
  EXPECT_EQ(status.message, "pure_pursuit: no estimate or no reference");
  EXPECT_TRUE(command.input.isZero());
}

TEST(PurePursuitController, RejectsASearchStepNotSmallerThanItsWindow) {
  PurePursuitController controller;
  fr::ParameterSet parameters = fr::defaults(PurePursuitController::schema());
  parameters.set("search_window_s", 0.5);
  parameters.set("search_step_s", 0.5);
  const fr::Status status = controller.configure(parameters, {});
  ASSERT_FALSE(status);
  EXPECT_EQ(status.message(),
            "search_step_s (0.500000 s) must be smaller than search_window_s (0.500000 s)");
}

TEST(PurePursuitController, DeclaresEveryParameterWithUnitDocAndADefaultInRange) {
  const fr::ParameterSchema schema = PurePursuitController::schema();
  ASSERT_EQ(schema.specs().size(), 10u);
  for (const fr::ParameterSpec& spec : schema.specs()) {
    SCOPED_TRACE(spec.key);
    EXPECT_FALSE(spec.doc.empty());
    ASSERT_TRUE(spec.default_value.has_value());
    if (spec.type == fr::ParameterType::real) {
      EXPECT_FALSE(spec.unit.empty());
      const double value = std::get<double>(*spec.default_value);
      EXPECT_GE(value, *spec.minimum);
      EXPECT_LE(value, *spec.maximum);
    }
    if (spec.type == fr::ParameterType::string) {
      const std::string& value = std::get<std::string>(*spec.default_value);
      EXPECT_NE(std::find(spec.choices.begin(), spec.choices.end(), value), spec.choices.end());
    }
  }
}

}  // namespace
}  // namespace pure_pursuit
