// The ISL-LMPC's two tick phases at the paper's settings (N = 15, 0.2 s, figure-8 reference):
// lmpc_prepare samples and transforms the reference window; lmpc_feedback transforms the
// estimate, solves the QP and transforms the input back. The paper reports 1.2 ms / 33 us.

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

struct Fixture {
  Fixture(const std::string& solver, bool unconstrained_first)
      : figure8({}, fm::VehicleConstants{}) {
    context.reference = &figure8;
    fr::ParameterSet parameters = defaults();
    parameters.set("qp_solver", solver);
    parameters.set("unconstrained_first", unconstrained_first);
    if (!controller.configure(parameters, context) || !controller.activate()) std::abort();
    // On the first arc, 10 cm off and 0.05 rad rotated: a typical tick.
    estimate.state = figure8.at(30.0).state;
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
  Fixture f("riccati_ipm", true);
  for (auto _ : state) {
    benchmark::DoNotOptimize(f.controller.prepare(30.0));
  }
}

void lmpc_feedback(benchmark::State& state, const std::string& solver, bool unconstrained_first) {
  Fixture f(solver, unconstrained_first);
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
}

}  // namespace

BENCHMARK(lmpc_prepare);
// The default: the precomputed unconstrained optimum, valid here (no speed bound binds).
BENCHMARK_CAPTURE(lmpc_feedback, default, std::string("riccati_ipm"), true);
// Every solve through the interior point solvers, as when a speed bound binds.
BENCHMARK_CAPTURE(lmpc_feedback, riccati_ipm, std::string("riccati_ipm"), false);
BENCHMARK_CAPTURE(lmpc_feedback, sparse_ipm, std::string("sparse_ipm"), false);

BENCHMARK_MAIN();
