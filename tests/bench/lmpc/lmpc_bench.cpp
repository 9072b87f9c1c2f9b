// The ISL-LMPC's two tick phases at the paper's settings (N = 15, 0.2 s, figure-8 reference,
// |z3|, |z4|, |z7|, |z8| <= 2 m/s): lmpc_prepare samples and transforms the reference window;
// lmpc_feedback transforms the estimate, solves the QP and transforms the input back. Two ticks:
// a typical one (on the first arc, 10 cm off: no bound binds) and one 4 s behind the reference,
// where the LMPC wants to catch up and the speed bounds bind (13 active). The paper reports
// 1.2 ms / 33 us.

#include <benchmark/benchmark.h>

#include <cmath>

#include "furrow/lmpc/lmpc_controller.hpp"
#include "furrow/model/adaptive_kinematic_model.hpp"
#include "furrow/reference/figure8_reference.hpp"

namespace {

namespace fm = furrow::model;
namespace fr = furrow::runtime;
using furrow::lmpc::LmpcController;

fr::ParameterSet defaults() {
  const fr::ParameterSchema schema = LmpcController::schema();
  fr::ParameterSet set;
  for (const auto& spec : schema.specs()) set.set(spec.key, *spec.default_value);
  return set;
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
  for (auto _ : state) {
    state.PauseTiming();
    (void)f.controller.prepare(30.0);
    state.ResumeTiming();
    const fr::TickStatus status = f.controller.feedback(request, f.command);
    if (!status.usable()) state.SkipWithError("QP failed");
    benchmark::DoNotOptimize(f.command);
  }
  std::vector<double> d(f.controller.diagnostic_names().size());
  f.controller.diagnostics(d);
  state.counters["qp_iterations"] = d[0];
  state.counters["active_bounds"] = f.controller.qp().active_bound_count();
}

}  // namespace

BENCHMARK(lmpc_prepare);
// The default: the condensed active-set solver, warm-started from the previous (shifted) set.
BENCHMARK_CAPTURE(lmpc_feedback, default, Case{});
BENCHMARK_CAPTURE(lmpc_feedback, binding, Case{.behind_s = 4.0});
BENCHMARK_CAPTURE(lmpc_feedback, binding_cold, Case{.warm_start = false, .behind_s = 4.0});
// The interior point path: the precomputed unconstrained optimum when it keeps the bounds,
// riccati_ipm when a bound binds; and every solve through the interior point solvers.
BENCHMARK_CAPTURE(lmpc_feedback, riccati_ipm_unconstrained_first, Case{.solver = "riccati_ipm"});
BENCHMARK_CAPTURE(lmpc_feedback, riccati_ipm_binding,
                  Case{.solver = "riccati_ipm", .behind_s = 4.0});
BENCHMARK_CAPTURE(lmpc_feedback, riccati_ipm,
                  Case{.solver = "riccati_ipm", .unconstrained_first = false});
BENCHMARK_CAPTURE(lmpc_feedback, sparse_ipm,
                  Case{.solver = "sparse_ipm", .unconstrained_first = false});

BENCHMARK_MAIN();
