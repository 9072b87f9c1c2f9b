// One PurePursuitController::feedback on the paper's figure-8, with the default search
// (window 5 s, step 0.05 s: about 600 reference samples per tick) and a coarser one.
#include <benchmark/benchmark.h>

#include "furrow/model/adaptive_kinematic_model.hpp"
#include "furrow/reference/figure8_reference.hpp"
#include "furrow/runtime/parameter_checks.hpp"
#include "pure_pursuit_controller.hpp"

namespace {

namespace fr = furrow::runtime;
namespace fm = furrow::model;

void BM_PurePursuitFeedback(benchmark::State& state) {
  const fm::VehicleConstants vehicle{};
  const furrow::reference::Figure8Reference figure8(furrow::reference::Figure8Options{}, vehicle);
  const fr::ParameterSchema schema = pure_pursuit::PurePursuitController::schema();
  fr::ParameterSet parameters = fr::defaults(schema);
  parameters.set("search_step_s", static_cast<double>(state.range(0)) / 1000.0);
  pure_pursuit::PurePursuitController controller;
  fr::PluginContext context;
  context.vehicle = vehicle;
  context.reference = &figure8;
  if (!controller.configure(parameters, context) || !controller.activate()) {
    state.SkipWithError("configure failed");
    return;
  }
  fr::Estimate estimate;
  estimate.parameters = fm::full_traction(0.0);
  fr::Command previous;
  fr::Command command;
  double time_s = 0.0;
  for (auto _ : state) {
    estimate.state = figure8.at(time_s).state;
    estimate.state(fm::state::yt) += 0.2;
    benchmark::DoNotOptimize(
        controller.feedback({time_s, &estimate, &figure8, &previous}, command));
    benchmark::DoNotOptimize(command.input.data());
    previous = command;
    time_s += 0.2;
    if (time_s > figure8.duration_s()) time_s = 0.0;
  }
}
BENCHMARK(BM_PurePursuitFeedback)->Arg(50)->Arg(200)->ArgName("search_step_ms");

}  // namespace

BENCHMARK_MAIN();
