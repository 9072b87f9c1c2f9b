// PreparationWorker: the round trip of one job (start + wait, the per-tick overhead of
// run.parallel_prepare), and two equal preparations run serially vs on loop + worker thread.
// Wall-clock times: the point is what the loop thread waits for.

#include <benchmark/benchmark.h>

#include <cmath>

#include "preparation_worker.hpp"

namespace {

using furrow::runtime::PreparationWorker;
using furrow::runtime::WorkerJob;

struct Work {
  int iterations = 0;
  double value = 0.1;
  /// Arithmetic whose every step depends on the previous one: a stand-in for a preparation.
  static void run(void* self) noexcept {
    auto& work = *static_cast<Work*>(self);
    double v = work.value;
    for (int i = 0; i < work.iterations; ++i) v = std::fmod(v * 1.000001 + 0.001, 0.3);
    work.value = v;
  }
};

void BM_WorkerRoundTripOfAnEmptyJob(benchmark::State& state) {
  PreparationWorker worker;
  Work nothing;
  for (auto _ : state) {
    worker.start({&Work::run, &nothing});
    worker.wait();
  }
}
BENCHMARK(BM_WorkerRoundTripOfAnEmptyJob)->UseRealTime();

void BM_TwoPreparationsSerial(benchmark::State& state) {
  Work estimator{static_cast<int>(state.range(0))};
  Work controller{static_cast<int>(state.range(0))};
  for (auto _ : state) {
    Work::run(&estimator);
    Work::run(&controller);
    benchmark::DoNotOptimize(controller.value);
  }
}
BENCHMARK(BM_TwoPreparationsSerial)->Arg(2000)->Arg(20000)->UseRealTime();

void BM_TwoPreparationsParallel(benchmark::State& state) {
  PreparationWorker worker;
  Work estimator{static_cast<int>(state.range(0))};
  Work controller{static_cast<int>(state.range(0))};
  for (auto _ : state) {
    worker.start({&Work::run, &controller});
    Work::run(&estimator);
    worker.wait();
    benchmark::DoNotOptimize(controller.value);
  }
}
BENCHMARK(BM_TwoPreparationsParallel)->Arg(2000)->Arg(20000)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
