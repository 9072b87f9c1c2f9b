// The LMPC controller on eq. (1) in closed loop (RK4 plant, perfect estimate): follows the
// figure-8 from standstill and stops at its end, inputs within bounds; selectable QP backend;
// configuration errors; failures on bad input; diagnostics.

#include "furrow/lmpc/lmpc_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <optional>

#include "furrow/lmpc/state_transform.hpp"
#include "furrow/model/adaptive_kinematic_model.hpp"
#include "furrow/reference/figure8_reference.hpp"
#include "furrow/runtime/parameter_checks.hpp"

namespace furrow::lmpc {
namespace {

namespace fm = furrow::model;
namespace fr = furrow::runtime;

/// Eq. (1) with the drawbar angle closed by the hitch geometry, beta = psi^t - psi^i - delta^i
/// (common sign convention), so the plant is self-contained.
double drawbar_angle_rad(const fm::StateVector& x, const fm::InputVector& u) {
  return std::remainder(x(fm::state::psit) - x(fm::state::psii) - u(fm::input::delta_i),
                        2.0 * M_PI);
}

fm::StateVector step_plant(const fm::StateVector& x, const fm::InputVector& u, double period_s,
                           const fm::VehicleConstants& c) {
  constexpr int kSubsteps = 10;
  const double h = period_s / kSubsteps;
  fm::StateVector s = x;
  auto rate = [&](const fm::StateVector& y) {
    return fm::derivative<double>(y, u, fm::full_traction(drawbar_angle_rad(y, u)), c);
  };
  for (int i = 0; i < kSubsteps; ++i) {
    const fm::StateVector k1 = rate(s);
    const fm::StateVector k2 = rate(s + 0.5 * h * k1);
    const fm::StateVector k3 = rate(s + 0.5 * h * k2);
    const fm::StateVector k4 = rate(s + h * k3);
    s += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return s;
}

struct ClosedLoopResult {
  /// Largest change of each command from one tick to the next (delta^t, delta^i rad, HP %).
  fm::InputVector largest_step = fm::InputVector::Zero();
  double tractor_mean_m = 0.0;
  double tractor_max_m = 0.0;
  double final_speed_mps = 0.0;
  double final_distance_to_end_m = 0.0;
  bool inputs_in_bounds = true;
  bool all_ok = true;
  int held_ticks_at_start = 0;
};

/// The closed loop from standstill (or `start_offset_m` left of the path and at 1 m/s).
ClosedLoopResult run_closed_loop(const fr::ParameterSet& parameters, double extra_time_s,
                                 double start_offset_m = 0.0) {
  const fm::VehicleConstants vehicle{};
  reference::Figure8Options options;
  const reference::Figure8Reference figure8(options, vehicle);
  fr::PluginContext context;
  context.vehicle = vehicle;
  context.period_s = 0.2;
  context.reference = &figure8;
  LmpcController controller;
  EXPECT_TRUE(controller.configure(parameters, context));
  EXPECT_TRUE(controller.activate());

  fm::StateVector x = figure8.at(0.0).state;
  x(fm::state::v) = start_offset_m > 0.0 ? 1.0 : 0.0;  // Standstill unless started off the path.
  x(fm::state::yt) += start_offset_m;
  x(fm::state::yi) += start_offset_m;
  fr::Command command;
  fr::Estimate estimate;
  ClosedLoopResult result;
  const int ticks = static_cast<int>((figure8.duration_s() + extra_time_s) / context.period_s);
  int moving_ticks = 0;
  bool starting = true;
  for (int k = 0; k < ticks; ++k) {
    const double t = k * context.period_s;
    estimate.time_s = t;
    estimate.state = x;
    estimate.parameters = fm::full_traction(drawbar_angle_rad(x, command.input));
    const fr::Command previous = command;
    const fr::ControlRequest request{t, &estimate, &figure8, &previous};
    const fr::TickStatus status = controller.feedback(request, command);
    if (status.code != fr::TickCode::ok) result.all_ok = false;
    if (starting && controller.last_steering_held()) ++result.held_ticks_at_start;
    if (!controller.last_steering_held()) starting = false;
    const fm::InputVector& u = command.input;
    result.largest_step = result.largest_step.cwiseMax((u - previous.input).cwiseAbs());
    if (!u.allFinite() || std::abs(u(0)) > 35.0 * M_PI / 180.0 + 1e-12 ||
        std::abs(u(1)) > 25.0 * M_PI / 180.0 + 1e-12 || u(2) < 0.0 || u(2) > 100.0) {
      result.inputs_in_bounds = false;
    }
    EXPECT_TRUE(controller.prepare(t + context.period_s).usable());
    x = step_plant(x, u, context.period_s, vehicle);
    if (t + context.period_s <= figure8.duration_s()) {
      const fm::StateVector r = figure8.at(t + context.period_s).state;
      const double e_t = std::hypot(x(0) - r(0), x(1) - r(1));
      result.tractor_mean_m += e_t;
      result.tractor_max_m = std::max(result.tractor_max_m, e_t);
      ++moving_ticks;
    }
  }
  result.tractor_mean_m /= moving_ticks;
  result.final_speed_mps = x(fm::state::v);
  const fm::StateVector end = figure8.at(figure8.duration_s()).state;
  result.final_distance_to_end_m = std::hypot(x(0) - end(0), x(1) - end(1));
  return result;
}

TEST(LmpcController, FollowsTheFigureEightFromStandstillAndStopsAtItsEnd) {
  const ClosedLoopResult r = run_closed_loop(fr::defaults(LmpcController::schema()), 20.0);
  EXPECT_TRUE(r.all_ok);
  EXPECT_TRUE(r.inputs_in_bounds);
  // From v = 0 the steering is held straight until the vehicle has driven 1 m (the heading is
  // unobservable at rest); the hydrostat opens at its 50 %/s, so that takes 13 ticks (2.6 s).
  EXPECT_GE(r.held_ticks_at_start, 11);
  EXPECT_LE(r.held_ticks_at_start, 15);
  std::printf("steering held for %d ticks at the start\n", r.held_ticks_at_start);
  // Perfect estimate, no noise, no slip: the tractor lags the time-based reference while it
  // accelerates (tau = 2.05 s, the hydrostat at its rate limit): measured mean 11.3 cm, max
  // 1.70 m at the start; the paper's real vehicle had 19-37 cm.
  std::printf("tractor mean %.3f max %.3f m, final v %.4f m/s, %.3f m past the end\n",
              r.tractor_mean_m, r.tractor_max_m, r.final_speed_mps, r.final_distance_to_end_m);
  EXPECT_LT(r.tractor_mean_m, 0.15);
  EXPECT_LT(r.tractor_max_m, 2.0);
  // No assertion on the trailer here: eq. (1) integrates the trailer's position on its own
  // (no hitch constraint), so this plant's trailer drifts metres from any towed trailer over a
  // lap whatever the controller does. The trailer is checked on the simulated vehicle
  // (tests/integration/lmpc).
  // The reference stops at its end: HP to 0, the wheel speed decays with tau, steering held.
  // Coasting from 1 m/s with HP = 0 covers v tau = 2.05 m; the LMPC sees the stop 3 s ahead
  // and brakes early, so the vehicle overshoots the end by less than half of that (0.58 m).
  EXPECT_LT(r.final_speed_mps, 0.01);
  EXPECT_LT(r.final_distance_to_end_m, 1.5);
}

TEST(LmpcController, ActiveSetBandedAndSparseBackendsGiveTheSameClosedLoop) {
  // The condensed active-set solver against every tick through the interior point solvers
  // (no unconstrained shortcut).
  fr::ParameterSet parameters = fr::defaults(LmpcController::schema());
  const ClosedLoopResult active_set = run_closed_loop(parameters, 0.0);
  parameters.set("unconstrained_first", false);
  parameters.set("qp_solver", std::string("riccati_ipm"));
  const ClosedLoopResult banded = run_closed_loop(parameters, 0.0);
  parameters.set("qp_solver", std::string("sparse_ipm"));
  const ClosedLoopResult sparse = run_closed_loop(parameters, 0.0);
  EXPECT_TRUE(active_set.all_ok);
  EXPECT_TRUE(banded.all_ok);
  EXPECT_LT(banded.tractor_mean_m, 0.15);  // Measured 0.113 m (the standing start).
  EXPECT_TRUE(sparse.all_ok);
  // All converge to 1e-8 KKT residual on the same QPs; closed loops agree to ~1e-6 m.
  EXPECT_NEAR(sparse.tractor_mean_m, banded.tractor_mean_m, 1e-4);
  EXPECT_NEAR(active_set.tractor_mean_m, banded.tractor_mean_m, 1e-4);
}

TEST(LmpcController, HorizonIsThreeSecondsAtTheRunsPeriod) {
  fr::PluginContext context;
  context.period_s = 0.2;
  LmpcController controller;
  ASSERT_TRUE(controller.configure(fr::defaults(LmpcController::schema()), context));
  EXPECT_EQ(controller.horizon(), 15);
  context.period_s = 0.1;
  ASSERT_TRUE(controller.configure(fr::defaults(LmpcController::schema()), context));
  EXPECT_EQ(controller.horizon(), 30);
}

TEST(LmpcController, RejectsAZeroInputChangeWeight) {
  fr::ParameterSet parameters = fr::defaults(LmpcController::schema());
  parameters.set("input_change_weights", std::vector<double>{1.0, 0.0, 0.01, 0.01});
  LmpcController controller;
  const fr::Status status = controller.configure(parameters, fr::PluginContext{});
  EXPECT_FALSE(status);
  EXPECT_EQ(status.message(),
            "lmpc: input_change_weights: every entry must be > 0 (R must be positive definite)");
}

TEST(LmpcController, NonFiniteEstimateFailsAndHoldsSteeringWithHydrostatOff) {
  const fm::VehicleConstants vehicle{};
  const reference::Figure8Reference figure8(reference::Figure8Options{}, vehicle);
  fr::PluginContext context;
  context.reference = &figure8;
  LmpcController controller;
  ASSERT_TRUE(controller.configure(fr::defaults(LmpcController::schema()), context));
  ASSERT_TRUE(controller.activate());
  fr::Estimate estimate;
  estimate.state(fm::state::v) = std::nan("");
  fr::Command previous;
  previous.input << 0.1, -0.05, 60.0;
  fr::Command command;
  const fr::TickStatus status = controller.feedback({1.0, &estimate, &figure8, &previous}, command);
  EXPECT_EQ(status.code, fr::TickCode::failed);
  EXPECT_EQ(status.message, "lmpc: non-finite estimate");
  EXPECT_EQ(command.input, fm::InputVector(0.1, -0.05, 0.0));
}

TEST(LmpcController, CountsClampsInItsDiagnostics) {
  const fm::VehicleConstants vehicle{};
  const reference::Figure8Reference figure8(reference::Figure8Options{}, vehicle);
  fr::PluginContext context;
  context.reference = &figure8;
  LmpcController controller;
  fr::ParameterSet parameters = fr::defaults(LmpcController::schema());
  parameters.set("start_hold_distance_m", 0.0);  // A single tick in mid-run.
  ASSERT_TRUE(controller.configure(parameters, context));
  ASSERT_TRUE(controller.activate());
  const std::vector<std::string> names = controller.diagnostic_names();
  ASSERT_EQ(names.size(), 9u);
  EXPECT_EQ(names[3], "clamped_delta_t");
  EXPECT_EQ(names[7], "rate_limited");
  // 5 m left of the reference, at speed, heading along it: the LMPC asks for a hard left turn.
  fr::Estimate estimate;
  estimate.state = figure8.at(10.0).state;
  estimate.state(fm::state::yt) += 5.0;
  estimate.state(fm::state::yi) += 5.0;
  estimate.parameters = fm::full_traction(0.0);
  fr::Command previous;
  fr::Command command;
  ASSERT_TRUE(controller.feedback({10.0, &estimate, &figure8, &previous}, command).usable());
  std::vector<double> values(names.size());
  controller.diagnostics(values);
  EXPECT_EQ(values[2], 0.0);  // qp_status converged.
  EXPECT_GT(values[0], 0.0);
  EXPECT_LT(values[1], 1e-8);
  // The QP knows the steering's range and rate: it asks for exactly the 0.1 rad one period at
  // 0.5 rad/s allows (its stage-0 bound), so neither the range clamp nor the final rate limit
  // acts.
  EXPECT_NEAR(command.input(fm::input::delta_t), -0.1, 1e-9);
  EXPECT_EQ(values[3], 0.0);
  EXPECT_EQ(values[7], 0.0);
}

TEST(LmpcController, NoTickMovesACommandFurtherThanItsActuatorsRateLimitAllows) {
  // From standstill and from 3 m off the path at speed (the large disturbance that used to lock
  // the loop into a weave between the stops): every tick's change within rate x period.
  const fr::ParameterSet parameters = fr::defaults(LmpcController::schema());
  for (const double offset_m : {0.0, 3.0}) {
    SCOPED_TRACE(offset_m);
    const ClosedLoopResult r = run_closed_loop(parameters, 0.0, offset_m);
    EXPECT_TRUE(r.all_ok);
    std::printf("offset %.0f m: largest steps %.4f rad, %.4f rad, %.2f %%\n", offset_m,
                r.largest_step(0), r.largest_step(1), r.largest_step(2));
    EXPECT_LE(r.largest_step(fm::input::delta_t), 0.5 * 0.2 + 1e-12);
    EXPECT_LE(r.largest_step(fm::input::delta_i), 0.5 * 0.2 + 1e-12);
    EXPECT_LE(r.largest_step(fm::input::hp), 50.0 * 0.2 + 1e-9);
    EXPECT_LT(r.tractor_mean_m, 0.25);  // Measured 11.3 cm from standstill, 15.5 cm from 3 m.
  }
  // Negative control: with the rate limits lifted the same disturbance makes the commands
  // jump by more than the real actuators follow in a period.
  fr::ParameterSet fast = parameters;
  fast.set("actuators.tractor_steering.rate_limit_rad_per_s", 100.0);
  fast.set("actuators.hydrostat.rate_limit_pct_per_s", 1e4);
  const ClosedLoopResult r = run_closed_loop(fast, 0.0, 3.0);
  EXPECT_GT(r.largest_step(fm::input::delta_t), 0.2);
  EXPECT_GT(r.largest_step(fm::input::hp), 20.0);
}

TEST(LmpcController, PredictsFromTheMeasuredSteeringNotFromTheLastCommand) {
  // The steering lags its command (rate limit, lag): the prediction starts where the measured
  // angle is. Same estimate and previous command, the measurement says the steering is still
  // at 0 or already at the commanded 0.1 rad: the commands differ, and the controller's actuator
  // state is the measurement (gain 1).
  const fm::VehicleConstants vehicle{};
  const reference::Figure8Reference figure8(reference::Figure8Options{}, vehicle);
  fr::PluginContext context;
  context.reference = &figure8;
  fr::ParameterSet parameters = fr::defaults(LmpcController::schema());
  parameters.set("actuators.measurement_gain", 1.0);
  parameters.set("start_hold_distance_m", 0.0);  // A single tick in mid-run.
  // No rate bound binding, so the command shows what the prediction asks for.
  parameters.set("actuators.tractor_steering.rate_limit_rad_per_s", 100.0);
  fr::Estimate estimate;
  estimate.state = figure8.at(10.0).state;
  estimate.state(fm::state::yt) += 0.05;
  estimate.parameters = fm::full_traction(0.0);
  fr::Command previous;
  previous.input << 0.1, 0.0, 62.0;
  double commanded[2];
  for (int i = 0; i < 2; ++i) {
    LmpcController controller;
    ASSERT_TRUE(controller.configure(parameters, context));
    ASSERT_TRUE(controller.activate());
    fr::Measurement measurement;
    measurement.valid.fill(true);
    measurement.values(fm::output::delta_t) = i == 0 ? 0.0 : 0.1;
    measurement.values(fm::output::hp) = 62.0;
    fr::Command command;
    const fr::ControlRequest request{10.0, &estimate, &figure8, &previous, &measurement};
    ASSERT_TRUE(controller.feedback(request, command).usable());
    EXPECT_EQ(controller.actuator_positions()(fm::input::delta_t),
              measurement.values(fm::output::delta_t));
    commanded[i] = command.input(fm::input::delta_t);
  }
  std::printf("steering measured at 0: %.4f rad; at 0.1: %.4f rad\n", commanded[0], commanded[1]);
  // 5 cm left of the path, the last command a left turn. With the steering already at 0.1 rad
  // the vehicle yaws left now and the LMPC counters harder (measured -0.0205 rad) than when the
  // measured angle says the turn has not started (-0.0005 rad).
  EXPECT_LT(commanded[1], commanded[0] - 0.01);
}

}  // namespace
}  // namespace furrow::lmpc

namespace furrow::lmpc {
namespace {

/// Tractor part of the virtual input the command realises on a plant with traction `plant`,
/// against the one the LMPC asked for.
double tractor_virtual_input_miss(bool use_traction_estimates, const Traction& plant) {
  const fm::VehicleConstants vehicle{};
  const reference::Figure8Reference figure8(reference::Figure8Options{}, vehicle);
  fr::PluginContext context;
  context.reference = &figure8;
  fr::ParameterSet parameters = fr::defaults(LmpcController::schema());
  parameters.set("use_traction_estimates", use_traction_estimates);
  parameters.set("start_hold_distance_m", 0.0);  // A single tick in mid-run.
  // Actuators fast enough that no rate limit acts: this is about the traction in the maps.
  parameters.set("actuators.tractor_steering.rate_limit_rad_per_s", 100.0);
  parameters.set("actuators.hydrostat.rate_limit_pct_per_s", 1e4);
  LmpcController controller;
  EXPECT_TRUE(controller.configure(parameters, context));
  EXPECT_TRUE(controller.activate());
  fr::Estimate estimate;
  estimate.state = figure8.at(30.0).state;  // On the first arc, 10 cm off: no clamp.
  estimate.state(fm::state::yt) += 0.1;
  estimate.parameters << plant.mu, plant.kappa, plant.eta, 0.0;
  estimate.traction_estimated = true;
  fr::Command previous;
  previous.input << 0.2, 0.0, 62.0;
  fr::Command command;
  EXPECT_EQ(controller.feedback({30.0, &estimate, &figure8, &previous}, command).code,
            fr::TickCode::ok);
  std::vector<double> d(controller.diagnostic_names().size());
  controller.diagnostics(d);
  EXPECT_EQ(d[3] + d[5], 0.0);  // Neither tractor steering nor HP clamped.
  const VirtualInput realised = virtual_input(estimate.state, command.input, 0.0, plant, vehicle);
  return (realised.head<2>() - controller.last_virtual_input().head<2>()).norm();
}

/// One tick with the learnt traction `learnt` on the first arc, `offset_m` left of it, at wheel
/// speed `speed_mps` (the reference's when absent): its command and the across-track
/// input-change weight of the QP it used.
struct FirstArcTick {
  fm::InputVector command;
  double steering_change_weight = 0.0;
};

FirstArcTick tick_on_first_arc(const Traction& learnt, double offset_m,
                               std::optional<double> speed_mps = std::nullopt) {
  const fm::VehicleConstants vehicle{};
  const reference::Figure8Reference figure8(reference::Figure8Options{}, vehicle);
  fr::PluginContext context;
  context.reference = &figure8;
  fr::ParameterSet parameters = fr::defaults(LmpcController::schema());
  parameters.set("use_traction_estimates", true);
  parameters.set("start_hold_distance_m", 0.0);
  LmpcController controller;
  EXPECT_TRUE(controller.configure(parameters, context));
  EXPECT_TRUE(controller.activate());
  fr::Estimate estimate;
  estimate.state = figure8.at(30.0).state;
  estimate.state(fm::state::yt) += offset_m;
  if (speed_mps) estimate.state(fm::state::v) = *speed_mps;
  estimate.parameters << learnt.mu, learnt.kappa, learnt.eta, 0.0;
  estimate.traction_estimated = true;
  fr::Command previous;
  previous.input << 0.2, 0.0, 62.0;
  fr::Command command;
  EXPECT_TRUE(controller.feedback({30.0, &estimate, &figure8, &previous}, command).usable());
  return {command.input, controller.qp().qp().R.front()(1, 1)};
}

/// The command for a learnt traction `learnt` on the first arc, 10 cm off.
fm::InputVector command_with_learnt(const Traction& learnt) {
  return tick_on_first_arc(learnt, 0.1).command;
}

TEST(LmpcController, ALearntSideTractionBelowOneHalfIsTakenAsOneHalf) {
  // The NMHE's kappa, eta at a crawl are noise (down to 0.27 on ground at 1); the inverse map
  // divides by them. Below 0.5 the command is the one at 0.5; above, it follows the estimate.
  const fm::InputVector at_half = command_with_learnt({1.0, 0.5, 0.5});
  EXPECT_EQ(command_with_learnt({1.0, 0.27, 0.27}), at_half);
  EXPECT_NE(command_with_learnt({1.0, 0.6, 0.6}), at_half);  // Negative control.
}

TEST(LmpcController, WithLearnedTractionTheCommandRealisesTheWantedVirtualInput) {
  // Inverse and forward maps with the same mu, kappa: the tractor's u_z comes back to rounding.
  const Traction wet{0.8, 0.7, 0.7};
  EXPECT_LT(tractor_virtual_input_miss(true, wet), 1e-9);
  // The paper's version inverts with 1: on wet ground the realised u_z misses (HP acts at
  // 0.8, the steering at 0.7 of the assumed effect).
  EXPECT_GT(tractor_virtual_input_miss(false, wet), 0.01);
  // With full traction both versions are the same controller.
  EXPECT_LT(tractor_virtual_input_miss(false, Traction{}), 1e-9);
}

/// The across-track input-change weight at wheel speed `speed_mps` and learnt kappa `kappa`.
double steering_change_weight(double speed_mps, double kappa) {
  return tick_on_first_arc({1.0, kappa, 1.0}, 0.0, speed_mps).steering_change_weight;
}

TEST(LmpcController, PricesAChangeOfSteeringAngleTheSameAtEverySpeedAndSideTraction) {
  // One radian of steering change moves the across-track virtual input by kappa w^2 / L, so the
  // price of that radian is the weight times (kappa w^2)^2. The bank's speeds are 10 % apart,
  // each price within (1.05)^4 of the exact one, so two prices agree within a factor 1.1^4.
  const double grid = std::pow(1.1, 4);
  const double price_at_full = steering_change_weight(1.0, 1.0);
  for (double speed_mps : {0.6, 1.0, 1.4}) {
    for (double kappa : {1.0, 0.7, 0.5}) {
      const double price =
          steering_change_weight(speed_mps, kappa) * std::pow(kappa * speed_mps * speed_mps, 2);
      EXPECT_LE(std::abs(std::log(price / price_at_full)), std::log(grid))
          << "w " << speed_mps << ", kappa " << kappa;
    }
  }
  // Negative control: the weight of full traction at kappa 0.5 prices the radian at a quarter.
  const double unscheduled = steering_change_weight(1.0, 1.0) * std::pow(0.5, 2);
  EXPECT_GT(std::abs(std::log(unscheduled / price_at_full)), std::log(grid));
}

}  // namespace
}  // namespace furrow::lmpc

namespace furrow::lmpc {
namespace {

LmpcQp paper_qp(const std::string& solver, bool unconstrained_first, double max_velocity_mps) {
  LmpcSettings settings;
  settings.qp_solver = solver;
  settings.unconstrained_first = unconstrained_first;
  settings.max_velocity_mps = max_velocity_mps;
  return LmpcQp(discretise_exactly(2.05, 0.2), 15, settings);
}

/// Figure-8 window at t = 30 s; the start `behind_s` seconds back along the path and 10 cm off,
/// previous u_z = 0. Solves `a` and `b` and returns the largest difference of their du.
double input_change_difference(LmpcQp& a, LmpcQp& b, double behind_s = 0.0) {
  const reference::Figure8Reference figure8(reference::Figure8Options{}, fm::VehicleConstants{});
  for (int j = 0; j <= 15; ++j) {
    const LinearState r = to_linear_state<double>(figure8.at(30.0 + 0.2 * j).state, 1.0);
    a.set_reference(j, r);
    b.set_reference(j, r);
  }
  fm::StateVector x = figure8.at(30.0 - behind_s).state;
  x(fm::state::yt) += 0.1;
  const LinearState z0 = to_linear_state<double>(x, 1.0);
  const ocp::QpSolveReport ra = a.solve(z0, VirtualInput::Zero());
  const ocp::QpSolveReport rb = b.solve(z0, VirtualInput::Zero());
  EXPECT_TRUE(ra.solution_usable) << ra.message;
  EXPECT_TRUE(rb.solution_usable) << rb.message;
  EXPECT_LT(ra.kkt_residual, 1e-8);
  EXPECT_LT(rb.kkt_residual, 1e-8);
  EXPECT_LE((a.first_input() - b.first_input()).cwiseAbs().maxCoeff(),
            (a.input_changes() - b.input_changes()).cwiseAbs().maxCoeff());
  return (a.input_changes() - b.input_changes()).cwiseAbs().maxCoeff();
}

TEST(LmpcQp, UnconstrainedOptimumEqualsTheInteriorPointSolutionWhenNoBoundBinds) {
  // At 2 m/s no speed bound binds on the 1 m/s figure-8: the precomputed map is used and
  // agrees with riccati_ipm (converged to 1e-8 KKT residual) to 1e-6.
  LmpcQp fast = paper_qp("riccati_ipm", true, 2.0);
  LmpcQp ipm = paper_qp("riccati_ipm", false, 2.0);
  EXPECT_LT(input_change_difference(fast, ipm), 1e-6);
  EXPECT_TRUE(fast.last_solve_was_unconstrained());
}

TEST(LmpcQp, InteriorPointSolverRunsWhenASpeedBoundBinds) {
  // At 0.9 m/s the 1 m/s reference needs more: the prediction violates the bound, the
  // interior point solver takes over and both give the same constrained solution.
  LmpcQp fast = paper_qp("riccati_ipm", true, 0.9);
  LmpcQp ipm = paper_qp("riccati_ipm", false, 0.9);
  EXPECT_LT(input_change_difference(fast, ipm), 1e-6);
  EXPECT_FALSE(fast.last_solve_was_unconstrained());
}

/// Signed multiplier of each row from the interior point solution, in the condensed solver's
/// row order (kRowsPerStage per stage k = 0..N-1: the speeds at k + 1, the tractor's input
/// changes du_k, its commands c_k).
Eigen::VectorXd banded_bound_multipliers(const LmpcQp& qp) {
  constexpr int kBounded[] = {z::vxt, z::vyt, z::vxi, z::vyi};
  constexpr int kCommand = kLinearStateSize + kVirtualInputSize;  // c in xi.
  const ocp::OcpQpSolution& x = qp.solution();
  Eigen::VectorXd y(kRowsPerStage * qp.horizon());
  for (int k = 0; k < qp.horizon(); ++k) {
    const int first = k * kRowsPerStage;
    for (int j = 0; j < 4; ++j)
      y(first + row::speed + j) =
          x.lam_x_upper[k + 1](kBounded[j]) - x.lam_x_lower[k + 1](kBounded[j]);
    for (int j = 0; j < 2; ++j) {
      y(first + row::rate + j) = x.lam_u_upper[k](j) - x.lam_u_lower[k](j);
      y(first + row::level + j) =
          x.lam_x_upper[k + 1](kCommand + j) - x.lam_x_lower[k + 1](kCommand + j);
    }
  }
  return y;
}

TEST(LmpcQp, ActiveSetSolverAgreesWithTheInteriorPointSolverWithAndWithoutBindingBounds) {
  struct Case {
    double max_velocity_mps;
    double behind_s;  ///< How far the start lags the reference.
    int min_active;
  };
  // No bound (2 m/s, on the path); the 0.9 m/s bound under the 1 m/s reference; the paper's
  // 2 m/s bound when the vehicle is 4 s behind its reference and the LMPC wants to catch up.
  for (const Case& c : {Case{2.0, 0.0, 0}, Case{0.9, 0.0, 1}, Case{2.0, 4.0, 1}}) {
    SCOPED_TRACE(c.max_velocity_mps);
    SCOPED_TRACE(c.behind_s);
    LmpcQp active_set = paper_qp("condensed_active_set", true, c.max_velocity_mps);
    LmpcQp ipm = paper_qp("riccati_ipm", false, c.max_velocity_mps);
    ASSERT_NE(active_set.active_set(), nullptr);
    EXPECT_EQ(active_set.active_set()->blocks(), 4);  // x^t, y^t, x^i, y^i.
    // Both at the 1e-8 KKT residual of strongly convex QPs (R >= 0.01 I): du to 1e-6.
    EXPECT_LT(input_change_difference(active_set, ipm, c.behind_s), 1e-6);
    EXPECT_GE(active_set.active_bound_count(), c.min_active);
    if (c.min_active == 0) EXPECT_EQ(active_set.active_bound_count(), 0);
    // The multipliers are the same too (the IPM's are within ~1e-7 at its residual).
    EXPECT_LT((active_set.active_set()->multipliers() - banded_bound_multipliers(ipm))
                  .cwiseAbs()
                  .maxCoeff(),
              1e-5);
    std::printf("v_max %.1f, %.0f s behind: %d active bounds, largest multiplier %.3g\n",
                c.max_velocity_mps, c.behind_s, active_set.active_bound_count(),
                active_set.largest_bound_multiplier());
  }
}

}  // namespace
}  // namespace furrow::lmpc
