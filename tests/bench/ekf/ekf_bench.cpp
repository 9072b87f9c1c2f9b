// ekf_update: one feedback(y_k, u_{k-1}) of the EKF, i.e. RK4 prediction with its AutoDiff
// Jacobian, covariance propagation, and the gated GNSS and speed updates in Joseph form,
// on a realistic measurement of a turning vehicle.

#include <benchmark/benchmark.h>

#include <cmath>

#include "../support/percentile_statistic.hpp"
#include "furrow/ekf/ekf.hpp"

namespace {

using furrow::ekf::Ekf;
using furrow::ekf::EkfOptions;
namespace model = furrow::model;
namespace out = furrow::model::output;

constexpr int kSamples = 175;  // One lap of the circle below, so the sequence repeats seamlessly.
constexpr double kPeriodS = 0.2;
constexpr double kRadiusM = 5.0;
constexpr double kYawRateRadPerS = 2.0 * 3.14159265358979323846 / (kSamples * kPeriodS);

furrow::runtime::Measurement measurement_at(int sample) {
  // The tractor on a 5 m circle at ~0.9 m/s, the trailer 2.4 m behind along the heading.
  const double yaw = kYawRateRadPerS * kPeriodS * sample;
  furrow::runtime::Measurement measurement;
  measurement.time_s = kPeriodS * sample;
  measurement.values(out::xt) = kRadiusM * std::sin(yaw);
  measurement.values(out::yt) = kRadiusM * (1.0 - std::cos(yaw));
  measurement.values(out::xi) = measurement.values(out::xt) - 2.4 * std::cos(yaw);
  measurement.values(out::yi) = measurement.values(out::yt) - 2.4 * std::sin(yaw);
  measurement.values(out::v) = kYawRateRadPerS * kRadiusM;
  measurement.values(out::delta_t) = std::atan(1.4 / kRadiusM);
  measurement.values(out::delta_i) = -0.05;
  measurement.values(out::hp) = measurement.values(out::v) / 0.016;
  measurement.values(out::beta) = 0.05;
  measurement.valid.fill(true);
  return measurement;
}

void BM_ekf_update(benchmark::State& state) {
  EkfOptions options;
  options.rk4_substeps = static_cast<int>(state.range(0));
  options.gating_enabled = false;  // Always run both updates: the worst case.
  Ekf filter(options, model::VehicleConstants{});
  furrow::runtime::Command command;
  furrow::runtime::Estimate estimate;
  static furrow::runtime::Measurement samples[kSamples];
  for (int i = 0; i < kSamples; ++i) samples[i] = measurement_at(i);
  command.input << samples[0].values(out::delta_t), samples[0].values(out::delta_i),
      samples[0].values(out::hp);
  (void)filter.feedback(samples[0], command, estimate);
  int next = 1;
  for (auto _ : state) {
    furrow::runtime::TickStatus status = filter.feedback(samples[next], command, estimate);
    benchmark::DoNotOptimize(status);
    benchmark::DoNotOptimize(estimate);
    benchmark::ClobberMemory();
    next = (next + 1) % kSamples;
  }
}
BENCHMARK(BM_ekf_update)
    ->Name("ekf_update")
    ->Arg(1)
    ->Arg(2)
    ->ArgName("rk4_substeps")
    ->ComputeStatistics("p99", furrow::bench::p99);

// The prediction's share: one period of RK4 with its AutoDiff Jacobian.
void BM_ekf_discrete_model_with_jacobian(benchmark::State& state) {
  const int substeps = static_cast<int>(state.range(0));
  model::StateVector x;
  x << 3.0, -2.0, 0.7, 0.9, -3.4, 0.4, 0.9;
  const model::InputVector u(0.27, -0.05, 56.0);
  const model::ParameterVector p = model::full_traction(0.05);
  furrow::ekf::PeriodIntegrator integrator =
      furrow::ekf::make_period_integrator(model::VehicleConstants{}, kPeriodS, substeps);
  model::StateVector next;
  furrow::ekf::StateMatrix jacobian;
  Eigen::Matrix<double, model::kStateSize, model::kInputSize> input_jacobian;
  Eigen::Matrix<double, model::kStateSize, model::kParameterSize> parameter_jacobian;
  for (auto _ : state) {
    benchmark::DoNotOptimize(x);
    integrator.linearize(x, u, p, next, jacobian, input_jacobian, parameter_jacobian);
    benchmark::DoNotOptimize(next);
    benchmark::DoNotOptimize(jacobian);
  }
}
BENCHMARK(BM_ekf_discrete_model_with_jacobian)
    ->Name("ekf_discrete_model_with_jacobian")
    ->Arg(1)
    ->Arg(2)
    ->ArgName("rk4_substeps")
    ->ComputeStatistics("p99", furrow::bench::p99);

}  // namespace

BENCHMARK_MAIN();
