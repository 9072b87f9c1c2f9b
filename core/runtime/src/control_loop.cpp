#include "furrow/runtime/control_loop.hpp"

#include <cmath>
#include <memory>

#include "furrow/runtime/progress_bar.hpp"
#include "hook_guard.hpp"
#include "loop_log.hpp"
#include "loop_metrics.hpp"
#include "preparation_worker.hpp"
#include "realtime_threads.hpp"
#include "run_termination.hpp"
#include "sensor_watchdog.hpp"
#include "status_events.hpp"
#include "terminate_safe_stop.hpp"
#include "tick_executor.hpp"
#include "tick_schedule.hpp"

namespace furrow::runtime {

namespace {

DiagnosticNames diagnostic_names_of(const LoopParticipants& parts) {
  DiagnosticNames names{
      parts.estimator_diagnostics, parts.controller_diagnostics, parts.hardware_diagnostics, {}};
  for (std::size_t link = 0; link < parts.controller_fallbacks.size(); ++link) {
    for (const std::string& name : parts.controller_fallbacks[link].diagnostics) {
      names.fallbacks.push_back("fb" + std::to_string(link + 1) + "_" + name);
    }
  }
  return names;
}

/// "controller (nmpc)", or the instance name alone when the type is not known.
std::string label_of(const std::string& instance, const std::string& type) {
  return type.empty() ? instance : instance + " (" + type + ")";
}

/// Each slot's instance label, for contained exceptions and events.
struct SlotLabels {
  explicit SlotLabels(const LoopParticipants& parts)
      : hardware(label_of("hardware", parts.hardware_name)),
        estimator(label_of("estimator", parts.estimator_type)),
        controller(label_of("controller", parts.controller_type)) {}
  std::string hardware, estimator, controller;
};

/// The chain's fallbacks as the tick executor takes them, each with its label.
std::vector<ChainMember> fallback_members(const LoopParticipants& parts) {
  std::vector<ChainMember> members;
  for (const FallbackParticipant& fallback : parts.controller_fallbacks) {
    members.push_back(
        {fallback.controller, fallback.instance, label_of(fallback.instance, fallback.type)});
  }
  return members;
}

/// The report's per-fallback tick counts, sized before the first tick.
void size_fallback_counts(const LoopParticipants& parts, RunReport& report) {
  report.fallback_controllers.clear();
  for (const FallbackParticipant& fallback : parts.controller_fallbacks) {
    report.fallback_controllers.push_back({fallback.instance, fallback.type, 0});
  }
}

/// Each slot's diagnostic values, sized at setup and refilled (guarded) after every tick; the
/// fallbacks' too, every tick, so a switch's log shows what the fallback saw before it.
class DiagnosticValues {
 public:
  DiagnosticValues(const LoopParticipants& parts, const SlotLabels& labels)
      : estimator(parts.estimator_diagnostics.size(), TickRecord::kNotRun),
        controller(parts.controller_diagnostics.size(), TickRecord::kNotRun),
        hardware(parts.hardware_diagnostics.size(), TickRecord::kNotRun),
        estimator_guard_(labels.estimator, "diagnostics"),
        controller_guard_(labels.controller, "diagnostics"),
        hardware_guard_(labels.hardware, "diagnostics") {
    std::size_t count = 0;
    for (const FallbackParticipant& fallback : parts.controller_fallbacks) {
      fallback_guards_.emplace_back(label_of(fallback.instance, fallback.type), "diagnostics");
      count += fallback.diagnostics.size();
    }
    fallbacks.assign(count, TickRecord::kNotRun);
  }

  void collect(const LoopParticipants& parts, TickRecord& tick) noexcept {
    tick.est_diagnostics_status = fill(estimator_guard_, *parts.estimator, estimator);
    tick.ctl_diagnostics_status = fill(controller_guard_, *parts.controller, controller);
    tick.hw_diagnostics_status = fill(hardware_guard_, *parts.hardware, hardware);
    std::size_t first = 0;
    for (std::size_t link = 0; link < fallback_guards_.size(); ++link) {
      const FallbackParticipant& fallback = parts.controller_fallbacks[link];
      const std::span<double> values(fallbacks.data() + first, fallback.diagnostics.size());
      (void)fill(fallback_guards_[link], *fallback.controller, values);
      first += values.size();
    }
  }

  std::vector<double> estimator, controller, hardware;
  std::vector<double> fallbacks;  ///< Link 1's values, then link 2's, ...

 private:
  /// A plugin that throws here leaves no values: its row's cells stay empty.
  static TickStatus fill(HookGuard& guard, const Plugin& plugin,
                         std::span<double> values) noexcept {
    const TickStatus status = guard.call([&] {
      plugin.diagnostics(values);
      return TickStatus::ok();
    });
    if (!status.usable()) std::fill(values.begin(), values.end(), TickRecord::kNotRun);
    return status;
  }

  HookGuard estimator_guard_, controller_guard_, hardware_guard_;
  std::vector<HookGuard> fallback_guards_;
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
  LoopRun(const RunSettings& settings, const LoopParticipants& parts, const RunFiles& files,
          const std::atomic<bool>& stop_requested, RunReport& report)
      : settings_(settings),
        parts_(parts),
        files_(files),
        stop_requested_(stop_requested),
        report_(report),
        labels_(parts),
        worker_(make_worker(settings, report)),
        realtime_threads_(settings, worker_.get(), report),
        executor_(
            settings,
            {parts.hardware, parts.estimator, parts.controller, parts.reference, labels_.hardware,
             labels_.estimator, labels_.controller, fallback_members(parts)},
            worker_.get()),
        last_resort_(*parts.hardware, executor_.command(), labels_.hardware),
        schedule_(settings.mode == ClockMode::realtime, stop_requested),
        watchdog_(settings.sensor_timeout_s, 0.0),
        log_(diagnostic_names_of(parts)),
        metrics_(report),
        events_(report.events),
        termination_(settings, parts.hardware_name),
        diagnostics_(parts, labels_),
        truth_guard_(labels_.hardware, "truth"),
        tick_count_(tick_count_of(settings, *parts.reference)),
        progress_(settings.progress, tick_count_) {
    size_fallback_counts(parts, report);
  }

  void run() {
    if (open_events()) run_ticks();
    report_.stale_reads = watchdog_.stale_reads();
    report_.longest_sensor_gap_s = watchdog_.longest_age_s();
    const bool stopped_by_tick = report_.safe_stop.sent;
    termination_.finish(report_, executor_, watchdog_);
    if (!stopped_by_tick) {
      (void)events_.record(report_.simulated_time_s, kPlugins.hardware, "safe_stop",
                           report_.safe_stop.result);
    }
  }

 private:
  static constexpr EventPlugins kPlugins{};

  static std::unique_ptr<PreparationWorker> make_worker(const RunSettings& settings,
                                                        RunReport& report) {
    report.parallel_prepare = settings.parallel_prepare;
    if (!settings.parallel_prepare) return nullptr;
    return std::make_unique<PreparationWorker>();
  }

  bool open_events() {
    report_.events.file = "events.csv";
    const Status opened = events_.open(files_.events);
    if (opened) return true;
    report_.outcome = RunOutcome::fault;
    report_.message = opened.message();
    return false;
  }

  void run_ticks() {
    const LoopClock::time_point start = LoopClock::now();
    executor_.start(start);
    schedule_.start(start);
    for (std::uint64_t k = 0; k < tick_count_; ++k) {
      if (!tick(k)) break;
    }
    progress_.finish();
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

  /// Ground truth, guarded: a driver that throws here has none this tick.
  const TruthSample* read_truth(TickRecord& tick) noexcept {
    bool has_truth = false;
    tick.truth_status = truth_guard_.call([&] {
      has_truth = parts_.hardware->truth(truth_);
      return TickStatus::ok();
    });
    return has_truth && tick.truth_status.usable() ? &truth_ : nullptr;
  }

  /// Counts the tick in the run metrics, writes its log row and its events; false when a
  /// file could not be written.
  bool record(TickRecord& tick) {
    const reference::ReferencePoint ref = parts_.reference->at(tick.time_s);
    const TruthSample* truth = read_truth(tick);
    if (!log_.is_open() && !open_log(truth != nullptr)) return false;
    diagnostics_.collect(parts_, tick);
    const TickSample sample{
        tick,
        ref,
        executor_.measurement(),
        executor_.estimate(),
        executor_.command(),
        truth,
        body_errors(report_.tracking_from_truth, truth, tick, executor_.measurement(), ref)};
    metrics_.add(sample);
    const bool logged = log_.write({sample, diagnostics_.estimator, diagnostics_.controller,
                                    diagnostics_.hardware, diagnostics_.fallbacks});
    if (!logged) return fail("cannot write " + files_.log.string());
    if (!events_.record_tick(tick, kPlugins, executor_.fallback_statuses()))
      return fail("cannot write " + files_.events.string());
    return true;
  }

  bool fail(std::string message) {
    report_.outcome = RunOutcome::fault;
    report_.message = std::move(message);
    return false;
  }

  /// The header is fixed after the first read, when the driver knows whether it has truth.
  bool open_log(bool has_truth) {
    report_.tracking_from_truth = has_truth;
    const Status opened = log_.open(files_.log, has_truth);
    return opened ? true : fail(opened.message());
  }

  const RunSettings& settings_;
  const LoopParticipants& parts_;
  const RunFiles& files_;
  const std::atomic<bool>& stop_requested_;
  RunReport& report_;
  const SlotLabels labels_;
  std::unique_ptr<PreparationWorker> worker_;
  const RealtimeThreads realtime_threads_;
  TickExecutor executor_;
  const TerminateSafeStop last_resort_;
  TickSchedule schedule_;
  SensorWatchdog watchdog_;
  LoopLog log_;
  LoopMetrics metrics_;
  StatusEvents events_;
  RunTermination termination_;
  DiagnosticValues diagnostics_;
  HookGuard truth_guard_;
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

RunReport ControlLoop::run(const RunFiles& files, const std::atomic<bool>& stop_requested) {
  RunReport report;
  report.envelope = EnvelopeMetrics(settings_.envelope);
  LoopRun(settings_, parts_, files, stop_requested, report).run();
  return report;
}

RunReport ControlLoop::run(const std::filesystem::path& log_path,
                           const std::atomic<bool>& stop_requested) {
  std::filesystem::path events = log_path;
  events.replace_filename(log_path.stem().string() + ".events.csv");
  return run(RunFiles{log_path, events}, stop_requested);
}

}  // namespace furrow::runtime
