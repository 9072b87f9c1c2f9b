// The nmpc controller's contract outside closed-loop tracking: schema defaults are the
// paper's, configuration errors are named, failed solves never reach the command, and the
// diagnostics are filled.

#include <gtest/gtest.h>

#include <cmath>

#include "closed_loop.hpp"

namespace furrow::nmpc {
namespace {

using runtime::defaults;
using testing::CircleReference;
using testing::context_for;

constexpr double kDegree = 3.14159265358979323846 / 180.0;

TEST(NmpcSchema, DefaultsAreThePapersEquationNineWithTheSimulatedActuators) {
  NmpcSettings settings;
  ASSERT_TRUE(read_settings(defaults(NmpcController::schema()), 0.2, settings));
  EXPECT_EQ(settings.state_weight, (std::array<double, 7>{2, 2, 0, 4, 4, 0, 0}));
  EXPECT_EQ(settings.terminal_weight, (std::array<double, 7>{20, 20, 0, 40, 40, 0, 0}));
  // The paper's R with the hydrostat's change per full stroke (7 per (100 %)^2): with 7 per %^2
  // the default figure-8 ran 2.5 m off, the speed loop too stiff to leave standstill.
  EXPECT_EQ(settings.input_rate_weight, (std::array<double, 3>{7, 7, 0.0007}));
  EXPECT_EQ(settings.articulation, ocp::ArticulationSource::link_yaw);
  // The simulated vehicle's actuators (docs/sim.md).
  EXPECT_EQ(settings.actuators[0].rate_limit_per_s, 0.5);
  EXPECT_EQ(settings.actuators[1].rate_limit_per_s, 0.5);
  EXPECT_EQ(settings.actuators[2].rate_limit_per_s, 50.0);
  EXPECT_EQ(settings.actuators[0].time_constant_s, 0.3);
  EXPECT_EQ(settings.actuators[1].time_constant_s, 0.3);
  EXPECT_EQ(settings.actuators[2].time_constant_s, 0.2);
  EXPECT_EQ(settings.actuator_start, ActuatorStart::observer);
  EXPECT_DOUBLE_EQ(settings.tractor_steer_max_rad, 35 * kDegree);
  EXPECT_DOUBLE_EQ(settings.trailer_steer_max_rad, 25 * kDegree);
  EXPECT_EQ(settings.hydrostat_min_pct, 0.0);
  EXPECT_EQ(settings.hydrostat_max_pct, 100.0);
  EXPECT_EQ(settings.horizon_s, 3.0);
  EXPECT_EQ(settings.intervals, 15);
  EXPECT_EQ(settings.solver, NlpSolver::rti);
  EXPECT_EQ(settings.qp_solver, "riccati_ipm");
  EXPECT_TRUE(settings.qp_warm_start);
}

TEST(NmpcSchema, RejectsAPeriodThatIsNotAWholeNumberOfIntervals) {
  NmpcSettings settings;
  const runtime::Status status = read_settings(defaults(NmpcController::schema()), 0.3, settings);
  ASSERT_FALSE(status);
  EXPECT_EQ(status.message(),
            "nmpc: horizon_s: the control period run.period_s = 0.3 s must be a whole multiple "
            "of horizon_s / intervals = 3.0 / 15 = 0.2 s");
}

TEST(NmpcSchema, RejectsAnEmptyHydrostatRange) {
  runtime::ParameterSet parameters = defaults(NmpcController::schema());
  parameters.set(keys::kHydrostatMin, 100.0);
  NmpcSettings settings;
  const runtime::Status status = read_settings(parameters, 0.2, settings);
  ASSERT_FALSE(status);
  EXPECT_EQ(status.message(),
            "nmpc: bounds.hydrostat_min_pct: 100.0 must be below bounds.hydrostat_max_pct = 100.0");
}

TEST(NmpcController, NamesItsDiagnosticsAndFillsThemAfterATick) {
  const CircleReference circle(8.0, 1.0);
  NmpcController controller;
  ASSERT_TRUE(controller.configure(defaults(NmpcController::schema()), context_for(circle)));
  EXPECT_EQ(controller.diagnostic_names(),
            (std::vector<std::string>{"qp_iterations", "kkt_residual", "status", "cost",
                                      "reinitialisations", "qp_timeouts", "qp_path"}));
  runtime::Estimate estimate;
  estimate.state = circle.at(0.0).state;
  estimate.parameters = model::full_traction(0.0);
  runtime::Command previous;
  previous.input << std::atan(1.4 / 8.0), 0.0, 62.5;
  runtime::Command command = previous;
  const runtime::TickStatus status =
      controller.feedback({0.0, &estimate, &circle, &previous}, command);
  ASSERT_TRUE(status.usable()) << status.message;
  std::array<double, 6> values{};
  controller.diagnostics(values);
  EXPECT_GE(values[0], 1.0);  // QP iterations
  EXPECT_LE(values[0], controller.settings().qp_max_iterations);
  EXPECT_LT(values[1], controller.settings().qp_tolerance);  // converged QP
  EXPECT_EQ(values[2], 0.0);                                 // QpStatus::converged
  EXPECT_GT(values[3], 0.0);                                 // cost
  EXPECT_EQ(values[4], 1.0);                                 // the start's rollout
  EXPECT_EQ(values[5], 0.0);                                 // no time budget
}

TEST(NmpcController, ANonFiniteEstimateFailsAndLeavesTheCommandUntouched) {
  const CircleReference circle(8.0, 1.0);
  NmpcController controller;
  ASSERT_TRUE(controller.configure(defaults(NmpcController::schema()), context_for(circle)));
  runtime::Estimate estimate;
  estimate.state = circle.at(0.0).state;
  estimate.parameters = model::full_traction(0.0);
  runtime::Command previous;
  previous.input << 0.1, -0.05, 60.0;
  runtime::Command command = previous;
  ASSERT_TRUE(controller.feedback({0.0, &estimate, &circle, &previous}, command).usable());
  ASSERT_TRUE(controller.prepare(0.2).usable());

  estimate.state(model::state::psit) = std::nan("");
  runtime::Command untouched;
  untouched.input << 0.3, 0.2, 10.0;
  runtime::Command sent = untouched;
  const runtime::TickStatus status =
      controller.feedback({0.2, &estimate, &circle, &previous}, sent);
  EXPECT_EQ(status.code, runtime::TickCode::failed);
  EXPECT_EQ(status.message, "nmpc: non-finite estimate or previous command");
  EXPECT_EQ(sent.input, untouched.input);
  EXPECT_EQ(sent.mode, untouched.mode);

  // The next good estimate is served again, from a fresh rollout.
  estimate.state = circle.at(0.4).state;
  const long rollouts = controller.reinitialisations();
  EXPECT_TRUE(controller.prepare(0.4).usable());
  EXPECT_TRUE(controller.feedback({0.4, &estimate, &circle, &previous}, sent).usable());
  EXPECT_EQ(controller.reinitialisations(), rollouts + 1);
  EXPECT_TRUE(sent.input.allFinite());
}

TEST(NmpcController, ReportsAnUnknownQpSolverAtConfiguration) {
  const CircleReference circle(8.0, 1.0);
  runtime::ParameterSet parameters = defaults(NmpcController::schema());
  parameters.set(keys::kQpSolver, std::string("qpoases"));
  NmpcController controller;
  const runtime::Status status = controller.configure(parameters, context_for(circle));
  ASSERT_FALSE(status);
  EXPECT_EQ(status.message(),
            "nmpc: qp_solver: \"qpoases\" is not one of: \"riccati_ipm\", \"sparse_ipm\"");
}

TEST(NmpcController, IpoptModeSolvesTheSameProblemToConvergence) {
  const CircleReference circle(8.0, 1.0);
  // The plan is the command here, so that repeated feedbacks on one estimate see one problem
  // (the observer would move the actuators between them).
  runtime::ParameterSet parameters = defaults(NmpcController::schema());
  parameters.set(keys::kActuatorStart, std::string("command"));
  // R = 7 per %^2 keeps the NLP well scaled for Ipopt's L-BFGS Hessian (0.0007 per %^2 leaves it
  // at the iteration limit); the comparison is of the solvers, not of the tuning.
  parameters.set(keys::kInputRateWeight, std::vector<double>{7.0, 7.0, 7.0});
  const runtime::ParameterSet rti_parameters = parameters;
  parameters.set(keys::kSolver, std::string("ipopt"));
  NmpcController ipopt;
  ASSERT_TRUE(ipopt.configure(parameters, context_for(circle)));
  runtime::Estimate estimate;
  estimate.state = circle.at(0.0).state;
  estimate.state(model::state::yt) += 0.3;
  estimate.parameters = model::full_traction(0.0);
  runtime::Command previous;
  previous.input << std::atan(1.4 / 8.0), 0.0, 62.5;
  runtime::Command from_ipopt = previous;
  ASSERT_EQ(ipopt.feedback({0.0, &estimate, &circle, &previous}, from_ipopt).code,
            runtime::TickCode::ok);
  EXPECT_EQ(ipopt.last_result().termination, ocp::OcpTermination::converged);

  // RTI ticks on a frozen estimate and time converge to the same NLP solution: compare the
  // first input. Prepared at the same time (no shift) by re-sending the same request.
  NmpcController rti;
  ASSERT_TRUE(rti.configure(rti_parameters, context_for(circle)));
  runtime::Command from_rti = previous;
  for (int round = 0; round < 30; ++round) {
    ASSERT_TRUE(rti.feedback({0.0, &estimate, &circle, &previous}, from_rti).usable());
  }
  // The QP tolerance (1e-6) bounds how close RTI gets; inputs agree to ~1e-4 in rad and %.
  EXPECT_NEAR(from_rti.input(0), from_ipopt.input(0), 1e-4);
  EXPECT_NEAR(from_rti.input(1), from_ipopt.input(1), 1e-4);
  EXPECT_NEAR(from_rti.input(2), from_ipopt.input(2), 1e-3);
}

}  // namespace
}  // namespace furrow::nmpc
