// The ISL-LMPC's two tick phases at the paper's settings (N = 15, 0.2 s, figure-8 reference,
// |z3|, |z4|, |z7|, |z8| <= 2 m/s): lmpc_prepare samples and transforms the reference window;
// lmpc_feedback transforms the estimate, solves the QP and transforms the input back. Two ticks:
// a typical one (on the first arc, 10 cm off: no bound binds) and one 4 s behind the reference,
// where the LMPC wants to catch up and the speed bounds bind (13 active). The paper reports
// 1.2 ms / 33 us.

#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>

#include "furrow/lmpc/lmpc_controller.hpp"
#include "furrow/lmpc/state_transform.hpp"
#include "furrow/model/adaptive_kinematic_model.hpp"
#include "furrow/reference/figure8_reference.hpp"
#include "furrow/runtime/parameter_checks.hpp"

namespace {

namespace fm = furrow::model;
namespace fr = furrow::runtime;
using furrow::lmpc::LmpcController;

fr::ParameterSet defaults() {
  return fr::defaults(LmpcController::schema());
}

struct Case {
  std::string solver = "condensed_active_set";
  bool unconstrained_first = true;  ///< Interior point backends.
  bool warm_start = true;           ///< condensed_active_set.
  double behind_s = 0.0;            ///< The estimate lags the reference by this much.
};

struct Fixture {
  explicit Fixture(const Case& c) : figure8({}, fm::VehicleConstants{}) {
    context.reference = &figure8;
    fr::ParameterSet parameters = defaults();
    parameters.set("qp_solver", c.solver);
    parameters.set("unconstrained_first", c.unconstrained_first);
    parameters.set("warm_start", c.warm_start);
    if (!controller.configure(parameters, context) || !controller.activate()) std::abort();
    // On the first arc, 10 cm off and 0.05 rad rotated: a typical tick; or further back.
    estimate.state = figure8.at(30.0 - c.behind_s).state;
    estimate.state(fm::state::yt) += 0.1;
    estimate.state(fm::state::psit) += 0.05;
    estimate.parameters = fm::full_traction(0.02);
    previous.input << 0.2, 0.0, 62.0;
  }
  furrow::reference::Figure8Reference figure8;
  fr::PluginContext context;
  LmpcController controller;
  fr::Estimate estimate;
  fr::Command previous;
  fr::Command command;
};

void lmpc_prepare(benchmark::State& state) {
  Fixture f(Case{});
  for (auto _ : state) {
    benchmark::DoNotOptimize(f.controller.prepare(30.0));
  }
}

void lmpc_feedback(benchmark::State& state, const Case& c) {
  Fixture f(c);
  const fr::ControlRequest request{30.0, &f.estimate, &f.figure8, &f.previous};
  // Timed by steady_clock around feedback alone: PauseTiming/ResumeTiming around prepare read
  // the process CPU clock (system calls) and cost more than the feedback itself.
  for (auto _ : state) {
    (void)f.controller.prepare(30.0);
    const auto start = std::chrono::steady_clock::now();
    const fr::TickStatus status = f.controller.feedback(request, f.command);
    const auto stop = std::chrono::steady_clock::now();
    state.SetIterationTime(std::chrono::duration<double>(stop - start).count());
    if (!status.usable()) state.SkipWithError("QP failed");
    benchmark::DoNotOptimize(f.command);
  }
  std::vector<double> d(f.controller.diagnostic_names().size());
  f.controller.diagnostics(d);
  state.counters["qp_iterations"] = d[0];
  state.counters["active_bounds"] = f.controller.qp().active_bound_count();
}

/// The QP alone on the same ticks (no transforms, no paused timer around prepare).
void lmpc_qp_solve(benchmark::State& state, const Case& c) {
  const furrow::reference::Figure8Reference figure8({}, fm::VehicleConstants{});
  furrow::lmpc::LmpcSettings settings;
  settings.qp_solver = c.solver;
  settings.unconstrained_first = c.unconstrained_first;
  settings.warm_start = c.warm_start;
  const fm::VehicleConstants vehicle{};
  furrow::lmpc::LmpcQp qp(furrow::lmpc::discretise_exactly(vehicle.speed_time_constant_s, 0.2), 15,
                          settings);
  for (int j = 0; j <= 15; ++j) {
    qp.set_reference(j,
                     furrow::lmpc::to_linear_state<double>(figure8.at(30.0 + 0.2 * j).state, 1.0));
  }
  fm::StateVector x = figure8.at(30.0 - c.behind_s).state;
  x(fm::state::yt) += 0.1;
  const furrow::lmpc::LinearState z0 = furrow::lmpc::to_linear_state<double>(x, 1.0);
  const furrow::lmpc::VirtualInput previous = furrow::lmpc::VirtualInput::Zero();
  for (auto _ : state) {
    benchmark::DoNotOptimize(qp.solve(z0, previous));
  }
  state.counters["active_bounds"] = qp.active_bound_count();
}

}  // namespace

BENCHMARK(lmpc_prepare);
// The default: the condensed active-set solver, warm-started from the previous (shifted) set.
BENCHMARK_CAPTURE(lmpc_feedback, default, Case{})->UseManualTime();
BENCHMARK_CAPTURE(lmpc_feedback, binding, Case{.behind_s = 4.0})->UseManualTime();
BENCHMARK_CAPTURE(lmpc_feedback, binding_cold, Case{.warm_start = false, .behind_s = 4.0})
    ->UseManualTime();
// The interior point path: the precomputed unconstrained optimum when it keeps the bounds,
// riccati_ipm when a bound binds; and every solve through the interior point solvers.
BENCHMARK_CAPTURE(lmpc_feedback, riccati_ipm_unconstrained_first, Case{.solver = "riccati_ipm"})
    ->UseManualTime();
BENCHMARK_CAPTURE(lmpc_feedback, riccati_ipm_binding,
                  Case{.solver = "riccati_ipm", .behind_s = 4.0})
    ->UseManualTime();
BENCHMARK_CAPTURE(lmpc_feedback, riccati_ipm,
                  Case{.solver = "riccati_ipm", .unconstrained_first = false})
    ->UseManualTime();
BENCHMARK_CAPTURE(lmpc_feedback, sparse_ipm,
                  Case{.solver = "sparse_ipm", .unconstrained_first = false})
    ->UseManualTime();

BENCHMARK_CAPTURE(lmpc_qp_solve, default, Case{});
BENCHMARK_CAPTURE(lmpc_qp_solve, binding, Case{.behind_s = 4.0});
BENCHMARK_CAPTURE(lmpc_qp_solve, binding_cold, Case{.warm_start = false, .behind_s = 4.0});

BENCHMARK_MAIN();
