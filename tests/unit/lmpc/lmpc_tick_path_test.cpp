// The LMPC's tick path (prepare, feedback) allocates nothing: from standstill along the figure-8,
// with no speed bound binding and when one binds on most ticks, through the condensed active-set
// solver (warm and cold) and the interior point path (unconstrained first, or every tick), and
// on a non-finite estimate.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "allocation_counter.hpp"
#include "furrow/lmpc/lmpc_controller.hpp"
#include "furrow/model/adaptive_kinematic_model.hpp"
#include "furrow/reference/figure8_reference.hpp"
#include "furrow/runtime/parameter_checks.hpp"

namespace furrow::lmpc {
namespace {

namespace fm = furrow::model;
namespace fr = furrow::runtime;

static_assert(noexcept(std::declval<LmpcController&>().prepare(0.0)));
static_assert(noexcept(std::declval<LmpcController&>().feedback(
    std::declval<const fr::ControlRequest&>(), std::declval<fr::Command&>())));

fr::ParameterSet defaults() {
  return fr::defaults(LmpcController::schema());
}

/// Eq. (1) over one period by RK4 (outside the counted calls), drawbar angle from the hitch.
fm::StateVector step_plant(const fm::StateVector& x, const fm::InputVector& u, double period_s,
                           const fm::VehicleConstants& c) {
  auto rate = [&](const fm::StateVector& y) {
    const double beta = std::remainder(y(fm::state::psit) - y(fm::state::psii) - u(1), 2 * M_PI);
    return fm::derivative<double>(y, u, fm::full_traction(beta), c);
  };
  constexpr int kSubsteps = 4;
  const double h = period_s / kSubsteps;
  fm::StateVector s = x;
  for (int i = 0; i < kSubsteps; ++i) {
    const fm::StateVector k1 = rate(s);
    const fm::StateVector k2 = rate(s + 0.5 * h * k1);
    const fm::StateVector k3 = rate(s + 0.5 * h * k2);
    const fm::StateVector k4 = rate(s + h * k3);
    s += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return s;
}

struct TickPathCounts {
  long allocations = 0;
  int failed_ticks = 0;
  int solver_ticks = 0;   ///< Ticks not answered by the unconstrained-first shortcut.
  int binding_ticks = 0;  ///< Ticks with a speed bound's multiplier > 1e-6.
  int max_iterations = 0;
  int total_iterations = 0;
};

/// `ticks` closed-loop ticks from standstill on the figure-8; a NaN estimate at tick `nan_tick`.
TickPathCounts run(const fr::ParameterSet& parameters, int ticks, int nan_tick = -1) {
  const fm::VehicleConstants vehicle{};
  const reference::Figure8Reference figure8(reference::Figure8Options{}, vehicle);
  fr::PluginContext context;
  context.vehicle = vehicle;
  context.period_s = 0.2;
  context.reference = &figure8;
  LmpcController controller;
  EXPECT_TRUE(controller.configure(parameters, context));
  EXPECT_TRUE(controller.activate());

  fm::StateVector x = figure8.at(0.0).state;
  x(fm::state::v) = 0.0;
  fr::Estimate estimate;
  fr::Command command;
  fr::Command previous;
  TickPathCounts counts;
  for (int k = 0; k < ticks; ++k) {
    const double t = k * context.period_s;
    estimate.time_s = t;
    estimate.state = x;
    if (k == nan_tick) estimate.state(fm::state::v) = std::numeric_limits<double>::quiet_NaN();
    estimate.parameters = fm::full_traction(0.0);
    previous = command;
    const fr::ControlRequest request{t, &estimate, &figure8, &previous};
    fr::TickStatus feedback_status, prepare_status;
    counts.allocations += furrow::testing::allocations_during([&] {
      feedback_status = controller.feedback(request, command);
      prepare_status = controller.prepare(t + context.period_s);
    });
    if (k != nan_tick) {
      counts.failed_ticks += !feedback_status.usable() + !prepare_status.usable();
    } else {
      EXPECT_FALSE(feedback_status.usable());  // The failure path is counted as well.
    }
    const LmpcQp& qp = controller.qp();
    if (k != nan_tick) {
      counts.solver_ticks += !qp.last_solve_was_unconstrained();
      counts.binding_ticks += qp.largest_bound_multiplier() > 1e-6;
      std::vector<double> diagnostics(controller.diagnostic_names().size());
      controller.diagnostics(diagnostics);
      counts.max_iterations = std::max(counts.max_iterations, static_cast<int>(diagnostics[0]));
      counts.total_iterations += static_cast<int>(diagnostics[0]);
    }
    x = step_plant(x, command.input, context.period_s, vehicle);
  }
  return counts;
}

// 75 ticks = 15 s: accelerating from standstill onto the first arc of the 1 m/s figure-8.
constexpr int kTicks = 75;

fr::ParameterSet with_solver(const std::string& solver, double max_velocity_mps) {
  fr::ParameterSet parameters = defaults();
  parameters.set("qp_solver", solver);
  parameters.set("max_velocity_mps", max_velocity_mps);
  return parameters;
}

TEST(LmpcTickPath, PrepareAndFeedbackAllocateNothingWhenNoBoundBinds) {
  for (const std::string solver : {"condensed_active_set", "riccati_ipm"}) {
    SCOPED_TRACE(solver);
    const TickPathCounts counts = run(with_solver(solver, 2.0), kTicks);
    EXPECT_EQ(counts.allocations, 0);
    EXPECT_EQ(counts.failed_ticks, 0);
  }
}

TEST(LmpcTickPath, PrepareAndFeedbackAllocateNothingWhenASpeedBoundBindsOnMostTicks) {
  // A 0.9 m/s bound under the 1 m/s reference: from the time the vehicle is up to speed the
  // optimum rides the bound, so the active-set solver adds (and, warm, keeps) active bounds,
  // and the interior point path runs riccati_ipm (20 x 4) with the bound active.
  struct Case {
    std::string solver;
    bool warm_start;
  };
  std::vector<int> total_iterations;
  for (const Case& c : {Case{"condensed_active_set", true}, Case{"condensed_active_set", false},
                        Case{"riccati_ipm", true}}) {
    SCOPED_TRACE(c.solver + (c.warm_start ? " warm" : " cold"));
    fr::ParameterSet parameters = with_solver(c.solver, 0.9);
    parameters.set("warm_start", c.warm_start);
    const TickPathCounts counts = run(parameters, kTicks);
    EXPECT_EQ(counts.allocations, 0);
    EXPECT_EQ(counts.failed_ticks, 0);
    // Measured 36 of 75: the hydrostat's rate limit makes the vehicle reach the bound later.
    EXPECT_GT(counts.binding_ticks, kTicks / 3);
    std::printf(
        "%s%s: %d of %d ticks with a binding speed bound, iterations at most %d, %d in all\n",
        c.solver.c_str(), c.warm_start ? "" : " (cold)", counts.binding_ticks, kTicks,
        counts.max_iterations, counts.total_iterations);
    total_iterations.push_back(counts.total_iterations);
  }
  // The shifted active set of the previous tick is close to this tick's: measured 663 adds plus
  // releases warm against 872 cold over the 75 ticks (the rate and range bounds move with the
  // speed, so less of the set carries over than with the speed bounds alone).
  EXPECT_LT(total_iterations[0], total_iterations[1]);
}

TEST(LmpcTickPath, EveryTickThroughTheInteriorPointSolverAllocatesNothing) {
  fr::ParameterSet parameters = with_solver("riccati_ipm", 0.9);
  parameters.set("unconstrained_first", false);
  const TickPathCounts counts = run(parameters, kTicks, /*nan_tick=*/40);
  EXPECT_EQ(counts.allocations, 0);
  EXPECT_EQ(counts.failed_ticks, 0);
  EXPECT_EQ(counts.solver_ticks, kTicks - 1);
}

TEST(LmpcTickPath, ANonFiniteEstimateOnTheActiveSetPathAllocatesNothing) {
  const TickPathCounts counts = run(with_solver("condensed_active_set", 0.9), kTicks, 40);
  EXPECT_EQ(counts.allocations, 0);
  EXPECT_EQ(counts.failed_ticks, 0);
}

// Negative control: the counter this file relies on sees a dynamic Eigen temporary, the
// regression a tick path is most likely to bring, so the tests above can fail.
TEST(LmpcTickPathNegativeControl, TheCounterSeesAnEigenTemporary) {
  EXPECT_GT(::furrow::testing::allocations_of_an_eigen_temporary(), 0);
}

}  // namespace
}  // namespace furrow::lmpc
