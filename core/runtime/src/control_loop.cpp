#include "furrow/runtime/control_loop.hpp"

#include <cmath>
#include <memory>

#include "furrow/runtime/progress_bar.hpp"
#include "loop_log.hpp"
#include "loop_metrics.hpp"
#include "preparation_worker.hpp"
#include "realtime_threads.hpp"
#include "run_termination.hpp"
#include "sensor_watchdog.hpp"
#include "tick_executor.hpp"
#include "tick_schedule.hpp"

namespace furrow::runtime {

namespace {

DiagnosticNames diagnostic_names_of(const LoopParticipants& parts) {
  return {parts.estimator_diagnostics, parts.controller_diagnostics, parts.hardware_diagnostics};
}

/// Each slot's diagnostic values, sized at setup and refilled after every tick.
struct DiagnosticValues {
  explicit DiagnosticValues(const LoopParticipants& parts)
      : estimator(parts.estimator_diagnostics.size(), TickRecord::kNotRun),
        controller(parts.controller_diagnostics.size(), TickRecord::kNotRun),
        hardware(parts.hardware_diagnostics.size(), TickRecord::kNotRun) {}

  void collect(const LoopParticipants& parts) noexcept {
    parts.estimator->diagnostics(estimator);
    parts.controller->diagnostics(controller);
    parts.hardware->diagnostics(hardware);
  }

  std::vector<double> estimator, controller, hardware;
};

/// Ticks at t = 0, period, ..., up to and including the duration.
std::uint64_t tick_count_of(const RunSettings& settings, const reference::Reference& reference) {
  const double duration_s =
      settings.duration_s > 0.0 ? settings.duration_s : reference.duration_s();
  return static_cast<std::uint64_t>(std::floor(duration_s / settings.period_s + 1e-9)) + 1;
}

/// One run: the pieces a tick needs, created at setup, and the order a tick runs them in.
class LoopRun {
 public:
  LoopRun(const RunSettings& settings, const LoopParticipants& parts,
          const std::filesystem::path& log_path, const std::atomic<bool>& stop_requested,
          RunReport& report)
      : settings_(settings),
        parts_(parts),
        log_path_(log_path),
        stop_requested_(stop_requested),
        report_(report),
        worker_(make_worker(settings, report)),
        realtime_threads_(settings, worker_.get(), report),
        executor_(settings, {parts.hardware, parts.estimator, parts.controller, parts.reference},
                  worker_.get()),
        schedule_(settings.mode == ClockMode::realtime, stop_requested),
        watchdog_(settings.sensor_timeout_s, 0.0),
        log_(diagnostic_names_of(parts)),
        metrics_(report),
        termination_(settings.fault_tolerance_ticks, parts.hardware_name),
        diagnostics_(parts),
        tick_count_(tick_count_of(settings, *parts.reference)),
        progress_(settings.progress, tick_count_) {}

  void run() {
    const LoopClock::time_point start = LoopClock::now();
    executor_.start(start);
    schedule_.start(start);
    for (std::uint64_t k = 0; k < tick_count_; ++k) {
      if (!tick(k)) break;
    }
    progress_.finish();
    report_.stale_reads = watchdog_.stale_reads();
    report_.longest_sensor_gap_s = watchdog_.longest_age_s();
    termination_.finish(report_, executor_, watchdog_);
  }

 private:
  static std::unique_ptr<PreparationWorker> make_worker(const RunSettings& settings,
                                                        RunReport& report) {
    report.parallel_prepare = settings.parallel_prepare;
    if (!settings.parallel_prepare) return nullptr;
    return std::make_unique<PreparationWorker>();
  }

  /// Runs tick k; returns false when the run ends with it.
  bool tick(std::uint64_t k) {
    TickRecord tick;
    tick.time_s = static_cast<double>(k) * settings_.period_s;
    tick.jitter_us = schedule_.wait_for(tick.time_s);
    executor_.read(tick);
    const bool timed_out = watchdog_.observe(tick.read_clock_s, tick.read_status);
    tick.sensor_age_s = watchdog_.age_s();
    if (termination_.final_tick_due(timed_out, stop_requested_.load(std::memory_order_relaxed),
                                    report_)) {
      executor_.safe_stop_tick(tick);
      report_.safe_stop = {true, tick.write_status};
    } else {
      executor_.feedback_half(tick);
      executor_.preparation_half(tick);
    }
    if (!record(tick)) return false;
    ++report_.ticks;
    report_.simulated_time_s = tick.time_s;
    progress_.update(k + 1, tick.time_s);
    return !termination_.ends_after(tick, report_);
  }

  /// Counts the tick in the run metrics and writes its log row; false when the log failed.
  bool record(const TickRecord& tick) {
    const reference::ReferencePoint ref = parts_.reference->at(tick.time_s);
    const TruthSample* truth = parts_.hardware->truth(truth_) ? &truth_ : nullptr;
    if (!log_.is_open() && !open_log(truth != nullptr)) return false;
    diagnostics_.collect(parts_);
    const TickSample sample{
        tick,
        ref,
        executor_.measurement(),
        executor_.estimate(),
        executor_.command(),
        truth,
        body_errors(report_.tracking_from_truth, truth, tick, executor_.measurement(), ref)};
    metrics_.add(sample);
    if (log_.write(
            {sample, diagnostics_.estimator, diagnostics_.controller, diagnostics_.hardware})) {
      return true;
    }
    report_.outcome = RunOutcome::fault;
    report_.message = "cannot write " + log_path_.string();
    return false;
  }

  /// The header is fixed after the first read, when the driver knows whether it has truth.
  bool open_log(bool has_truth) {
    report_.tracking_from_truth = has_truth;
    const Status opened = log_.open(log_path_, has_truth);
    if (opened) return true;
    report_.outcome = RunOutcome::fault;
    report_.message = opened.message();
    return false;
  }

  const RunSettings& settings_;
  const LoopParticipants& parts_;
  const std::filesystem::path& log_path_;
  const std::atomic<bool>& stop_requested_;
  RunReport& report_;
  std::unique_ptr<PreparationWorker> worker_;
  const RealtimeThreads realtime_threads_;
  TickExecutor executor_;
  TickSchedule schedule_;
  SensorWatchdog watchdog_;
  LoopLog log_;
  LoopMetrics metrics_;
  RunTermination termination_;
  DiagnosticValues diagnostics_;
  TruthSample truth_;
  std::uint64_t tick_count_;
  ProgressBar progress_;
};

}  // namespace

ControlLoop::ControlLoop(RunSettings settings, LoopParticipants participants)
    : settings_(settings), parts_(std::move(participants)) {}

std::vector<LogColumn> ControlLoop::log_columns(bool with_truth) const {
  return loop_log_columns(diagnostic_names_of(parts_), with_truth);
}

RunReport ControlLoop::run(const std::filesystem::path& log_path,
                           const std::atomic<bool>& stop_requested) {
  RunReport report;
  report.envelope = EnvelopeMetrics(settings_.envelope);
  LoopRun(settings_, parts_, log_path, stop_requested, report).run();
  return report;
}

}  // namespace furrow::runtime
