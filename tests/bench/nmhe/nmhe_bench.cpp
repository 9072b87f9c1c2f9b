// nmhe_prepare / nmhe_feedback: the two halves of one NMHE real-time iteration (default
// options: N = 15, 10 augmented states, 3 inputs) on measurements of the simulated vehicle driving
// a slalom on wet ground with the paper's noise. Each phase is timed on its own (manual time),
// the other runs untimed in between. The feedback solves the newest node; the preparation
// completes the last feedback's window first (qp.defer_window). The clock is the thread's CPU
// time, so that time the process spends descheduled on a loaded machine does not count.

#include <benchmark/benchmark.h>
#include <time.h>

#include <vector>

#include "../../unit/nmhe/nmhe_sim_drive.hpp"
#include "../support/percentile_statistic.hpp"
#include "furrow/nmhe/nmhe.hpp"

namespace {

using furrow::nmhe::Nmhe;
using furrow::nmhe::NmheOptions;
namespace runtime = furrow::runtime;

constexpr int kSamples = 1500;  // 300 s; the estimator restarts (untimed) when it wraps.

const std::vector<runtime::Measurement>& recorded_measurements() {
  static const std::vector<runtime::Measurement> measurements = [] {
    std::vector<runtime::Measurement> out;
    static const furrow::nmhe::testing::StartPose start;
    furrow::sim::SimulatedVehicle vehicle;
    if (!vehicle.configure(furrow::nmhe::testing::wet_ground_parameters(20.0),
                           furrow::nmhe::testing::drive_context(start, 9))) {
      return out;
    }
    if (!vehicle.activate()) return out;
    runtime::Measurement m;
    for (int k = 0; k < kSamples; ++k) {
      (void)vehicle.read(0.2 * k, m);
      out.push_back(m);
      (void)vehicle.write(furrow::nmhe::testing::slalom_command(0.2 * k));
    }
    return out;
  }();
  return measurements;
}

double thread_cpu_s() {
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

enum class Phase { prepare, feedback };

void run(benchmark::State& state, Phase phase) {
  const auto& samples = recorded_measurements();
  if (samples.size() != static_cast<std::size_t>(kSamples)) {
    state.SkipWithError("could not simulate the measurements");
    return;
  }
  Nmhe nmhe(NmheOptions{}, furrow::model::VehicleConstants{});
  runtime::Estimate estimate;
  int next = 0;
  // Fill the window first: the numbers are for the steady state.
  for (; next < 20; ++next) {
    (void)nmhe.feedback(samples[next], estimate);
    (void)nmhe.prepare();
  }
  long qp_iterations = 0;
  long ticks = 0;
  const long backend_before = nmhe.counters().backend_qp_solves;
  for (auto _ : state) {
    if (next == kSamples) {
      nmhe.reset();  // Counters restart too: the share below covers the last pass.
      for (next = 0; next < 20; ++next) {
        (void)nmhe.feedback(samples[next], estimate);
        (void)nmhe.prepare();
      }
    }
    const double t0 = thread_cpu_s();
    runtime::TickStatus status = nmhe.feedback(samples[next], estimate);
    const double t1 = thread_cpu_s();
    runtime::TickStatus prepared = nmhe.prepare();
    const double t2 = thread_cpu_s();
    benchmark::DoNotOptimize(status);
    benchmark::DoNotOptimize(prepared);
    benchmark::DoNotOptimize(estimate);
    state.SetIterationTime(phase == Phase::feedback ? t1 - t0 : t2 - t1);
    qp_iterations += nmhe.counters().qp_iterations;
    ++ticks;
    ++next;
  }
  if (ticks > 0) {
    state.counters["qp_iterations"] = static_cast<double>(qp_iterations) / ticks;
    // Share of QPs the prepared recursion left to the interior point (an active bound before
    // the newest node, or a failed acceptance test); the rest cost no interior-point iteration.
    state.counters["backend_share"] =
        static_cast<double>(nmhe.counters().backend_qp_solves - backend_before) / ticks;
  }
}

void BM_nmhe_prepare(benchmark::State& state) {
  run(state, Phase::prepare);
}
void BM_nmhe_feedback(benchmark::State& state) {
  run(state, Phase::feedback);
}

// Repetitions come from --benchmark_repetitions (tests/bench/figures.py passes them).
BENCHMARK(BM_nmhe_prepare)
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond)
    ->ComputeStatistics("p99", furrow::bench::p99);
BENCHMARK(BM_nmhe_feedback)
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond)
    ->ComputeStatistics("p99", furrow::bench::p99);

}  // namespace

BENCHMARK_MAIN();
