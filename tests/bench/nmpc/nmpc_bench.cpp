// nmpc_prepare / nmpc_feedback: the two halves of one RTI tick of the paper's NMPC (nx = 13
// with the actuator lags and the input-rate augmentation, nu = 3, N = 15, default settings) in
// closed loop with the kinematic model on a circle. Each iteration runs a full tick; only the
// named half is timed (manual time, steady_clock), and the mean of 2000 is one repetition; the
// repetitions come from --benchmark_repetitions (tests/bench/figures.py passes them), with
// their median and p99 (tests/bench/support/percentile_statistic.hpp).
//
// nmpc_tick_prepare / nmpc_tick_feedback: the same halves tick by tick, for their tail: one
// repetition is one tick (one iteration) of a closed loop that is kicked 0.5 m sideways every
// 50 ticks, so that the rate and steering bounds switch on and off as in the figure-8 runs; the
// aggregates over 1000 repetitions are the median, p99 and max of single ticks.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include "../support/percentile_statistic.hpp"
#include "closed_loop.hpp"
#include "furrow/nmpc/nmpc_controller.hpp"
#include "furrow/ocp/rk4_integrator.hpp"
#include "furrow/ocp/vehicle_kinematics.hpp"
#include "furrow/runtime/parameter_checks.hpp"

namespace {

using furrow::model::ParameterVector;
using furrow::model::StateVector;
using Clock = std::chrono::steady_clock;

using furrow::nmpc::testing::kPeriodS;
constexpr double kRadiusM = 8.0;
constexpr double kSpeedMps = 1.0;

class Loop {
 public:
  // The plant of the closed-loop tests: the hitch angle follows from the state (a towed trailer).
  Loop()
      : plant_(furrow::ocp::VehicleKinematics{{}, furrow::ocp::ArticulationSource::state}, kPeriodS,
               10) {
    furrow::runtime::ParameterSet parameters =
        furrow::runtime::defaults(furrow::nmpc::NmpcController::schema());
    furrow::runtime::PluginContext context;
    context.period_s = kPeriodS;
    context.reference = &circle_;
    if (!controller_.configure(parameters, context)) std::abort();
    state_ = circle_.at(0.0).state;
    command_.input << std::atan(1.4 / kRadiusM), 0.0,
        kSpeedMps / furrow::model::VehicleConstants{}.hydrostat_gain_mps_per_pct;
    estimate_.parameters = furrow::model::full_traction(0.0);
    for (int i = 0; i < 20; ++i) {
      feedback();
      prepare();
    }
  }

  /// Moves the plant `lateral_m` to the left of its heading (a disturbance the loop must reject).
  void kick(double lateral_m) {
    state_(0) -= lateral_m * std::sin(state_(2));
    state_(1) += lateral_m * std::cos(state_(2));
    state_(3) -= lateral_m * std::sin(state_(2));
    state_(4) += lateral_m * std::cos(state_(2));
  }

  double feedback() {
    estimate_.time_s = time_s_;
    estimate_.state = state_;
    const furrow::runtime::ControlRequest request{time_s_, &estimate_, &circle_, &command_};
    furrow::runtime::Command next = command_;
    const Clock::time_point start = Clock::now();
    const furrow::runtime::TickStatus status = controller_.feedback(request, next);
    const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    if (status.usable()) command_ = next;
    Eigen::VectorXd x_next(7);
    plant_.simulate(state_, command_.input, slip_, x_next);
    state_ = x_next;
    return elapsed;
  }

  double prepare() {
    const Clock::time_point start = Clock::now();
    const furrow::runtime::TickStatus status = controller_.prepare(time_s_ + kPeriodS);
    const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    benchmark::DoNotOptimize(status);
    time_s_ += kPeriodS;
    return elapsed;
  }

  const furrow::nmpc::NmpcController& controller() const { return controller_; }
  /// Distance of the simulated tractor from the reference at the current time.
  double tractor_error_m() const {
    const StateVector reference = circle_.at(time_s_).state;
    return std::hypot(state_(0) - reference(0), state_(1) - reference(1));
  }

 private:
  furrow::nmpc::testing::CircleReference circle_{kRadiusM, kSpeedMps};
  furrow::nmpc::NmpcController controller_;
  furrow::ocp::Rk4Integrator<furrow::ocp::VehicleKinematics> plant_;
  ParameterVector slip_ = (ParameterVector() << 0.95, 0.9, 0.9, 0.0).finished();
  StateVector state_;
  furrow::runtime::Estimate estimate_;
  furrow::runtime::Command command_;
  double time_s_ = 0.0;
};

void nmpc_prepare(benchmark::State& state) {
  Loop loop;
  for (auto _ : state) {
    loop.feedback();
    state.SetIterationTime(loop.prepare());
  }
}
BENCHMARK(nmpc_prepare)
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond)
    ->Iterations(2000)
    ->ComputeStatistics("p99", furrow::bench::p99);

void nmpc_feedback(benchmark::State& state) {
  Loop loop;
  double iterations = 0.0;
  for (auto _ : state) {
    state.SetIterationTime(loop.feedback());
    loop.prepare();
    iterations += loop.controller().last_result().iterations;
  }
  state.counters["qp_iterations"] = iterations / static_cast<double>(state.iterations());
  state.counters["reinitialisations"] = static_cast<double>(loop.controller().reinitialisations());
  state.counters["tractor_error_m"] = loop.tractor_error_m();
}
BENCHMARK(nmpc_feedback)
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond)
    ->Iterations(2000)
    ->ComputeStatistics("p99", furrow::bench::p99);

double slowest(const std::vector<double>& values) {
  return values.empty() ? 0.0 : *std::max_element(values.begin(), values.end());
}

constexpr int kKickEveryTicks = 50;
constexpr double kKickM = 0.5;

/// One tick of the kicked loop, which lives across repetitions (one repetition, one tick).
struct KickedLoop {
  Loop loop;
  long tick = 0;
  double prepare_s = 0.0;
  double feedback_s = 0.0;
  void step() {
    if (++tick % kKickEveryTicks == 0) loop.kick(kKickM);
    feedback_s = loop.feedback();
    prepare_s = loop.prepare();
  }
};

void nmpc_tick_feedback(benchmark::State& state) {
  static KickedLoop kicked;
  for (auto _ : state) {
    kicked.step();
    state.SetIterationTime(kicked.feedback_s);
  }
  state.counters["qp_iterations"] = kicked.loop.controller().last_result().iterations;
}

void nmpc_tick_prepare(benchmark::State& state) {
  static KickedLoop kicked;
  for (auto _ : state) {
    kicked.step();
    state.SetIterationTime(kicked.prepare_s);
  }
}

void per_tick(benchmark::internal::Benchmark* b) {
  b->UseManualTime()
      ->Unit(benchmark::kMicrosecond)
      ->Iterations(1)
      ->Repetitions(1000)
      ->ReportAggregatesOnly(true)
      ->ComputeStatistics("p99", furrow::bench::p99)
      ->ComputeStatistics("max", slowest);
}
BENCHMARK(nmpc_tick_feedback)->Apply(per_tick);
BENCHMARK(nmpc_tick_prepare)->Apply(per_tick);

}  // namespace

BENCHMARK_MAIN();
