#include "furrow/runtime/control_loop.hpp"

#include <time.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <limits>
#include <optional>

#include "furrow/runtime/progress_bar.hpp"
#include "preparation_worker.hpp"
#include "realtime_scheduling.hpp"
#include "sensor_watchdog.hpp"

namespace furrow::runtime {

namespace {

using Clock = std::chrono::steady_clock;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double microseconds_between(Clock::time_point begin, Clock::time_point end) noexcept {
  return std::chrono::duration<double, std::micro>(end - begin).count();
}

double seconds_between(Clock::time_point begin, Clock::time_point end) noexcept {
  return std::chrono::duration<double>(end - begin).count();
}

bool all_finite(const Estimate& estimate) noexcept {
  return estimate.state.allFinite() && estimate.parameters.allFinite();
}

/// Hydrostat to zero, steering held where it was: the vehicle rolls to a stop on its line.
Command fallback_command(const Command& previous) noexcept {
  Command command = previous;
  command.input(model::input::hp) = 0.0;
  if (!command.input.allFinite()) command.input.setZero();
  return command;
}

/// The fallback, flagged so the driver knows the run is over.
Command safe_stop_command(const Command& previous) noexcept {
  Command command = fallback_command(previous);
  command.mode = CommandMode::safe_stop;
  return command;
}

/// Sleeps until `deadline` on CLOCK_MONOTONIC; a stop request (its signal interrupts the
/// sleep with EINTR) ends the wait early so the safe stop goes out at once.
void sleep_until(Clock::time_point deadline, const std::atomic<bool>& stop_requested) noexcept {
  const auto since_epoch = deadline.time_since_epoch();
  timespec target{};
  target.tv_sec =
      static_cast<time_t>(std::chrono::duration_cast<std::chrono::seconds>(since_epoch).count());
  target.tv_nsec = static_cast<long>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(since_epoch).count() % 1'000'000'000);
  if (stop_requested.load(std::memory_order_relaxed)) return;  // Arrived during the last tick.
  // steady_clock is CLOCK_MONOTONIC with libstdc++ on Linux.
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &target, nullptr) == EINTR) {
    if (stop_requested.load(std::memory_order_relaxed)) return;
  }
}

/// Shortest text of a duration up to 3 significant digits ("1.2", "0.05").
std::string seconds_text(double seconds) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", seconds);
  return buffer;
}

/// Indices of the fixed columns, resolved once so the tick only does array stores.
struct ColumnIndex {
  std::size_t t, segment, ref, meas, est_state, est_param, cmd, cmd_mode, est_result, ctl_result,
      hw_result, fallback, est_prepare, est_feedback, ctl_prepare, ctl_feedback, hw_read, hw_write,
      prepare, latency, compute, jitter, overrun, deadline_miss, phase_deadline_miss, sensor_age,
      err_tractor, err_trailer, est_diag, ctl_diag, hw_diag, truth_state, truth_param;
};

ColumnIndex resolve_columns(const CsvLogWriter& log, std::size_t est_diagnostics,
                            std::size_t ctl_diagnostics, bool has_truth) {
  auto at = [&](std::string_view name) { return log.index_of(name); };
  ColumnIndex col{};
  col.t = at("t");
  col.segment = at("segment");
  col.ref = at("ref_xt");
  col.meas = at("meas_xt");
  col.est_state = at("est_xt");
  col.est_param = at("est_mu");
  col.cmd = at("cmd_delta_t");
  col.cmd_mode = at("cmd_mode");
  col.est_result = at("est_result");
  col.ctl_result = at("ctl_result");
  col.hw_result = at("hw_result");
  col.fallback = at("fallback");
  col.est_prepare = at("est_prepare_us");
  col.est_feedback = at("est_feedback_us");
  col.ctl_prepare = at("ctl_prepare_us");
  col.ctl_feedback = at("ctl_feedback_us");
  col.hw_read = at("hw_read_us");
  col.hw_write = at("hw_write_us");
  col.prepare = at("prepare_us");
  col.latency = at("feedback_latency_us");
  col.compute = at("tick_compute_us");
  col.jitter = at("jitter_us");
  col.overrun = at("overrun");
  col.deadline_miss = at("deadline_miss");
  col.phase_deadline_miss = at("phase_deadline_miss");
  col.sensor_age = at("sensor_age_s");
  col.err_tractor = at("err_tractor_m");
  col.err_trailer = at("err_trailer_m");
  col.est_diag = col.err_trailer + 1;
  col.ctl_diag = col.est_diag + est_diagnostics;
  col.hw_diag = col.ctl_diag + ctl_diagnostics;
  col.truth_state = has_truth ? at("true_xt") : CsvLogWriter::npos;
  col.truth_param = has_truth ? at("true_mu") : CsvLogWriter::npos;
  return col;
}

/// The controller's preparation as a worker job; it times itself on the worker's thread.
struct ControllerPreparation {
  Controller* controller = nullptr;
  double next_time_s = 0.0;
  TickStatus status = TickStatus::ok();
  Clock::time_point begin{}, end{};

  static void run(void* self) noexcept {
    auto& job = *static_cast<ControllerPreparation*>(self);
    job.begin = Clock::now();
    job.status = job.controller->prepare(job.next_time_s);
    job.end = Clock::now();
  }
};

/// What one tick did, for its log row. NaN marks a phase that did not run.
struct TickRecord {
  double time_s = 0.0;
  TickStatus read_status = TickStatus::ok();
  TickStatus write_status = TickStatus::ok();
  bool control_ran = false;  ///< False on the final (safe-stop) tick.
  TickStatus est_status = TickStatus::ok();
  TickStatus ctl_status = TickStatus::ok();
  bool fell_back = false;
  bool overran = false;
  bool deadline_missed = false;
  bool phase_deadline_missed = false;
  double read_us = kNaN, est_feedback_us = kNaN, ctl_feedback_us = kNaN, write_us = kNaN,
         est_prepare_us = kNaN, ctl_prepare_us = kNaN, prepare_us = kNaN, latency_us = kNaN,
         compute_us = kNaN, jitter_us = kNaN, sensor_age_s = kNaN;
};

void add_finite(MeanMax& accumulator, double value) noexcept {
  if (std::isfinite(value)) accumulator.add(value);
}

void accumulate_timing(PhaseTimes& timing, const TickRecord& tick) noexcept {
  add_finite(timing.hw_read_us, tick.read_us);
  add_finite(timing.est_feedback_us, tick.est_feedback_us);
  add_finite(timing.ctl_feedback_us, tick.ctl_feedback_us);
  add_finite(timing.hw_write_us, tick.write_us);
  add_finite(timing.est_prepare_us, tick.est_prepare_us);
  add_finite(timing.ctl_prepare_us, tick.ctl_prepare_us);
  add_finite(timing.prepare_us, tick.prepare_us);
  add_finite(timing.feedback_latency_us, tick.latency_us);
  add_finite(timing.tick_compute_us, tick.compute_us);
  add_finite(timing.jitter_us, tick.jitter_us);
}

/// SCHED_FIFO and CPU pinning for a realtime run; puts the loop thread back when destroyed.
class RealtimeThreads {
 public:
  RealtimeThreads(const RunSettings& settings, PreparationWorker* worker, RunReport& report) {
    if (settings.mode != ClockMode::realtime) return;
    const pthread_t loop = pthread_self();
    if (settings.realtime_priority > 0) {
      report.realtime_priority_requested = settings.realtime_priority;
      int error = set_fifo_priority(loop, settings.realtime_priority, &saved_);
      if (error == 0 && worker != nullptr) {
        error = set_fifo_priority(worker->native_handle(), settings.realtime_priority, nullptr);
      }
      report.realtime_priority_applied = error == 0;
      if (error != 0) {
        restore_scheduling(loop, saved_);
        saved_ = {};
        std::cerr << "furrow: warning: cannot run at SCHED_FIFO priority "
                  << settings.realtime_priority << " (" << std::strerror(error)
                  << "); continuing with normal scheduling\n";
      }
    }
    if (settings.loop_cpu >= 0) {
      pinned_ = true;
      (void)pthread_getaffinity_np(loop, sizeof affinity_, &affinity_);
      warn_if_unpinned("loop thread", settings.loop_cpu, pin_to_cpu(loop, settings.loop_cpu));
    }
    if (settings.worker_cpu >= 0 && worker != nullptr) {
      warn_if_unpinned("preparation worker", settings.worker_cpu,
                       pin_to_cpu(worker->native_handle(), settings.worker_cpu));
    }
  }
  ~RealtimeThreads() {
    restore_scheduling(pthread_self(), saved_);
    if (pinned_) (void)pthread_setaffinity_np(pthread_self(), sizeof affinity_, &affinity_);
  }
  RealtimeThreads(const RealtimeThreads&) = delete;
  RealtimeThreads& operator=(const RealtimeThreads&) = delete;

 private:
  static void warn_if_unpinned(const char* thread, int cpu, int error) {
    if (error == 0) return;
    std::cerr << "furrow: warning: cannot pin the " << thread << " to CPU " << cpu << " ("
              << std::strerror(error) << "); it runs unpinned\n";
  }

  SavedScheduling saved_{};
  bool pinned_ = false;
  cpu_set_t affinity_{};
};

}  // namespace

ControlLoop::ControlLoop(RunSettings settings, LoopParticipants participants)
    : settings_(settings), parts_(std::move(participants)) {}

std::vector<LogColumn> ControlLoop::log_columns(bool with_truth) const {
  std::vector<LogColumn> columns;
  auto add = [&](std::string name, ColumnKind kind = ColumnKind::real) {
    columns.push_back({std::move(name), kind});
  };
  add("t");
  add("segment", ColumnKind::text);
  for (const char* name : model::kStateNames) add(std::string("ref_") + name);
  for (const char* name : model::kOutputNames) add(std::string("meas_") + name);
  for (const char* name : model::kStateNames) add(std::string("est_") + name);
  for (const char* name : model::kParameterNames) add(std::string("est_") + name);
  for (const char* name : model::kInputNames) add(std::string("cmd_") + name);
  add("cmd_mode", ColumnKind::integer);
  add("est_result", ColumnKind::integer);
  add("ctl_result", ColumnKind::integer);
  add("hw_result", ColumnKind::integer);
  add("fallback", ColumnKind::integer);
  add("est_prepare_us");
  add("est_feedback_us");
  add("ctl_prepare_us");
  add("ctl_feedback_us");
  add("hw_read_us");
  add("hw_write_us");
  add("prepare_us");
  add("feedback_latency_us");
  add("tick_compute_us");
  add("jitter_us");
  add("overrun", ColumnKind::integer);
  add("deadline_miss", ColumnKind::integer);
  add("phase_deadline_miss", ColumnKind::integer);
  add("sensor_age_s");
  add("err_tractor_m");
  add("err_trailer_m");
  for (const auto& name : parts_.estimator_diagnostics) add("est_" + name);
  for (const auto& name : parts_.controller_diagnostics) add("ctl_" + name);
  for (const auto& name : parts_.hardware_diagnostics) add("hw_" + name);
  if (with_truth) {
    for (const char* name : model::kStateNames) add(std::string("true_") + name);
    for (const char* name : model::kParameterNames) add(std::string("true_") + name);
  }
  return columns;
}

RunReport ControlLoop::run(const std::filesystem::path& log_path,
                           const std::atomic<bool>& stop_requested) {
  RunReport report;
  Hardware& hardware = *parts_.hardware;
  Estimator& estimator = *parts_.estimator;
  Controller& controller = *parts_.controller;
  const reference::Reference& reference = *parts_.reference;

  const bool realtime = settings_.mode == ClockMode::realtime;
  const double period_s = settings_.period_s;
  const double duration_s =
      settings_.duration_s > 0.0 ? settings_.duration_s : reference.duration_s();
  // Ticks at t = 0, period, ..., up to and including the duration.
  const auto tick_count = static_cast<std::uint64_t>(std::floor(duration_s / period_s + 1e-9)) + 1;
  const double period_us = period_s * 1e6;
  const double deadline_us = settings_.deadline_fraction * period_us;

  // Setup: everything the ticks need is created here.
  std::vector<double> est_diag(parts_.estimator_diagnostics.size(), kNaN);
  std::vector<double> ctl_diag(parts_.controller_diagnostics.size(), kNaN);
  std::vector<double> hw_diag(parts_.hardware_diagnostics.size(), kNaN);

  std::optional<PreparationWorker> worker;
  if (settings_.parallel_prepare) worker.emplace();
  report.parallel_prepare = settings_.parallel_prepare;
  ControllerPreparation controller_preparation;
  controller_preparation.controller = &controller;
  const RealtimeThreads realtime_threads(settings_, worker ? &*worker : nullptr, report);

  CsvLogWriter log;
  ColumnIndex col{};
  bool log_open = false;

  ProgressBar progress(settings_.progress, tick_count);

  Measurement measurement;
  Estimate estimate;
  Command command;  // u_{k-1}, then u_k
  TruthSample truth;
  std::uint64_t consecutive_write_faults = 0;
  bool sensor_timed_out = false;

  const Clock::time_point start = Clock::now();
  SensorWatchdog watchdog(settings_.sensor_timeout_s, 0.0);
  for (std::uint64_t k = 0; k < tick_count; ++k) {
    TickRecord tick;
    tick.time_s = static_cast<double>(k) * period_s;
    const double time_s = tick.time_s;
    if (realtime) {
      const Clock::time_point scheduled = start + std::chrono::duration_cast<Clock::duration>(
                                                      std::chrono::duration<double>(time_s));
      sleep_until(scheduled, stop_requested);
      const double late_us = microseconds_between(scheduled, Clock::now());
      // A stop request cuts the sleep short: that tick kept no schedule to measure.
      if (late_us >= 0.0) tick.jitter_us = late_us;
    }

    const Clock::time_point t_read = Clock::now();
    tick.read_status = hardware.read(time_s, measurement);
    const Clock::time_point t_est = Clock::now();
    tick.read_us = microseconds_between(t_read, t_est);

    // Realtime: the data's age on the monotonic clock; fast: on the tick clock (deterministic).
    sensor_timed_out =
        watchdog.observe(realtime ? seconds_between(start, t_read) : time_s, tick.read_status);
    tick.sensor_age_s = watchdog.age_s();
    const bool stopping = stop_requested.load(std::memory_order_relaxed);

    if (sensor_timed_out || stopping) {
      // Final tick: no estimation or control, the safe stop is this tick's command.
      command = safe_stop_command(command);
      const Clock::time_point t_write = Clock::now();
      tick.write_status = hardware.write(command);
      const Clock::time_point t_done = Clock::now();
      report.safe_stop = {true, tick.write_status};
      tick.write_us = microseconds_between(t_write, t_done);
      tick.latency_us = microseconds_between(t_read, t_done);
      tick.compute_us = tick.latency_us;
      report.outcome = sensor_timed_out ? RunOutcome::sensor_timeout : RunOutcome::interrupted;
    } else {
      // Feedback half of the tick: read -> estimate -> control -> write.
      tick.control_ran = true;
      tick.est_status = TickStatus::failed("not run: no measurement");
      if (tick.read_status.usable()) {
        tick.est_status = estimator.feedback(measurement, command, estimate);
        if (tick.est_status.usable() && !all_finite(estimate)) {
          tick.est_status = TickStatus::failed("non-finite estimate");
        }
      }
      const Clock::time_point t_ctl = Clock::now();

      const Command previous_command = command;
      tick.ctl_status = TickStatus::failed("not run: no estimate");
      if (tick.est_status.usable()) {
        const ControlRequest request{time_s, &estimate, &reference, &previous_command,
                                     &measurement};
        tick.ctl_status = controller.feedback(request, command);
        if (tick.ctl_status.usable() && !command.input.allFinite()) {
          tick.ctl_status = TickStatus::failed("non-finite command");
        }
      }
      const Clock::time_point t_ctl_done = Clock::now();
      tick.est_feedback_us = microseconds_between(t_est, t_ctl);
      tick.ctl_feedback_us = microseconds_between(t_ctl, t_ctl_done);
      // A late command is one the vehicle has already driven past: in realtime it is replaced.
      tick.phase_deadline_missed =
          realtime && microseconds_between(t_est, t_ctl_done) > deadline_us;
      tick.fell_back = !tick.ctl_status.usable() ||
                       (tick.phase_deadline_missed &&
                        settings_.phase_deadline_action == PhaseDeadlineAction::fallback);
      if (tick.fell_back) command = fallback_command(previous_command);

      const Clock::time_point t_write = Clock::now();
      tick.write_status = hardware.write(command);
      const Clock::time_point t_prepare = Clock::now();

      // Preparation half: everything for t_{k+1} that does not need y_{k+1}. The two touch
      // disjoint state (each plugin's own; the controller's inputs were copied in its
      // feedback), and nothing else runs meanwhile, so running them at once changes nothing.
      TickStatus est_prepare_status = TickStatus::ok();
      TickStatus ctl_prepare_status = TickStatus::ok();
      Clock::time_point t_est_prepared;
      if (worker) {
        controller_preparation.next_time_s = time_s + period_s;
        worker->start({&ControllerPreparation::run, &controller_preparation});
        est_prepare_status = estimator.prepare();
        t_est_prepared = Clock::now();
        worker->wait();
        ctl_prepare_status = controller_preparation.status;
        tick.ctl_prepare_us =
            microseconds_between(controller_preparation.begin, controller_preparation.end);
      } else {
        est_prepare_status = estimator.prepare();
        t_est_prepared = Clock::now();
        ctl_prepare_status = controller.prepare(time_s + period_s);
        tick.ctl_prepare_us = microseconds_between(t_est_prepared, Clock::now());
      }
      const Clock::time_point t_done = Clock::now();

      tick.write_us = microseconds_between(t_write, t_prepare);
      tick.est_prepare_us = microseconds_between(t_prepare, t_est_prepared);
      tick.prepare_us = microseconds_between(t_prepare, t_done);
      tick.latency_us = microseconds_between(t_read, t_prepare);
      tick.compute_us = microseconds_between(t_read, t_done);

      if (!tick.est_status.usable()) ++report.estimator_failures;
      if (!tick.ctl_status.usable() && tick.est_status.usable()) ++report.controller_failures;
      if (!est_prepare_status.usable()) ++report.estimator_prepare_failures;
      if (!ctl_prepare_status.usable()) ++report.controller_prepare_failures;
      if (tick.fell_back) ++report.fallbacks;
      if (tick.phase_deadline_missed) ++report.phase_deadline_misses;
    }

    if (!tick.read_status.usable()) ++report.faults;
    if (!tick.write_status.usable()) {
      ++report.faults;
      ++consecutive_write_faults;
    } else {
      consecutive_write_faults = 0;
    }
    tick.overran = tick.compute_us > period_us;
    tick.deadline_missed = tick.compute_us > deadline_us;
    if (tick.overran) ++report.overruns;
    if (tick.deadline_missed) ++report.deadline_misses;
    accumulate_timing(report.timing, tick);

    const reference::ReferencePoint ref = reference.at(time_s);
    const bool has_truth = hardware.truth(truth);

    if (!log_open) {
      // The header is fixed after the first read, when the driver knows whether it has truth.
      report.tracking_from_truth = has_truth;
      const Status opened = log.open(log_path, log_columns(has_truth));
      if (!opened) {
        report.outcome = RunOutcome::fault;
        report.message = opened.message();
        break;
      }
      col = resolve_columns(log, est_diag.size(), ctl_diag.size(), has_truth);
      log_open = true;
    }

    // Euclidean error as in the paper: position against the reference at the same time, from
    // the truth in simulation and from the GNSS measurement otherwise.
    double err_tractor = kNaN;
    double err_trailer = kNaN;
    if (report.tracking_from_truth && has_truth) {
      err_tractor = std::hypot(truth.state(model::state::xt) - ref.state(model::state::xt),
                               truth.state(model::state::yt) - ref.state(model::state::yt));
      err_trailer = std::hypot(truth.state(model::state::xi) - ref.state(model::state::xi),
                               truth.state(model::state::yi) - ref.state(model::state::yi));
    } else if (!report.tracking_from_truth && tick.read_status.usable() &&
               measurement.gnss_valid()) {
      const auto& y = measurement.values;
      err_tractor = std::hypot(y(model::output::xt) - ref.state(model::state::xt),
                               y(model::output::yt) - ref.state(model::state::yt));
      err_trailer = std::hypot(y(model::output::xi) - ref.state(model::state::xi),
                               y(model::output::yi) - ref.state(model::state::yi));
    }
    if (std::isfinite(err_tractor)) report.tractor.add(ref.segment, err_tractor);
    if (std::isfinite(err_trailer)) report.trailer.add(ref.segment, err_trailer);

    estimator.diagnostics(est_diag);
    controller.diagnostics(ctl_diag);
    hardware.diagnostics(hw_diag);

    log.set(col.t, time_s);
    log.set_text(col.segment, reference::segment_name(ref.segment));
    for (int i = 0; i < model::kStateSize; ++i) log.set(col.ref + i, ref.state(i));
    if (tick.read_status.usable()) {
      for (int i = 0; i < model::kOutputSize; ++i) {
        if (measurement.valid[i]) log.set(col.meas + i, measurement.values(i));
      }
    }
    if (tick.control_ran && tick.est_status.usable()) {
      for (int i = 0; i < model::kStateSize; ++i) log.set(col.est_state + i, estimate.state(i));
      for (int i = 0; i < model::kParameterSize; ++i) {
        log.set(col.est_param + i, estimate.parameters(i));
      }
    }
    for (int i = 0; i < model::kInputSize; ++i) log.set(col.cmd + i, command.input(i));
    log.set(col.cmd_mode, static_cast<double>(command.mode));
    if (tick.control_ran) {
      log.set(col.est_result, static_cast<double>(tick.est_status.code));
      log.set(col.ctl_result, static_cast<double>(tick.ctl_status.code));
    }
    log.set(col.hw_result,
            static_cast<double>(std::max(tick.read_status.code, tick.write_status.code)));
    log.set(col.fallback, tick.fell_back ? 1.0 : 0.0);
    log.set(col.est_prepare, tick.est_prepare_us);
    log.set(col.est_feedback, tick.est_feedback_us);
    log.set(col.ctl_prepare, tick.ctl_prepare_us);
    log.set(col.ctl_feedback, tick.ctl_feedback_us);
    log.set(col.hw_read, tick.read_us);
    log.set(col.hw_write, tick.write_us);
    log.set(col.prepare, tick.prepare_us);
    log.set(col.latency, tick.latency_us);
    log.set(col.compute, tick.compute_us);
    log.set(col.jitter, tick.jitter_us);
    log.set(col.overrun, tick.overran ? 1.0 : 0.0);
    log.set(col.deadline_miss, tick.deadline_missed ? 1.0 : 0.0);
    log.set(col.phase_deadline_miss, tick.phase_deadline_missed ? 1.0 : 0.0);
    log.set(col.sensor_age, tick.sensor_age_s);
    log.set(col.err_tractor, err_tractor);
    log.set(col.err_trailer, err_trailer);
    for (std::size_t i = 0; i < est_diag.size(); ++i) log.set(col.est_diag + i, est_diag[i]);
    for (std::size_t i = 0; i < ctl_diag.size(); ++i) log.set(col.ctl_diag + i, ctl_diag[i]);
    for (std::size_t i = 0; i < hw_diag.size(); ++i) log.set(col.hw_diag + i, hw_diag[i]);
    if (col.truth_state != CsvLogWriter::npos && has_truth) {
      for (int i = 0; i < model::kStateSize; ++i) log.set(col.truth_state + i, truth.state(i));
      for (int i = 0; i < model::kParameterSize; ++i) {
        log.set(col.truth_param + i, truth.parameters(i));
      }
    }
    if (!log.commit()) {
      report.outcome = RunOutcome::fault;
      report.message = "cannot write " + log_path.string();
      break;
    }

    ++report.ticks;
    report.simulated_time_s = time_s;
    progress.update(k + 1, time_s);

    if (report.safe_stop.sent) break;  // The final tick.
    if (consecutive_write_faults >= settings_.fault_tolerance_ticks) {
      report.outcome = RunOutcome::fault;
      report.message = "hardware write failed on " + std::to_string(consecutive_write_faults) +
                       " consecutive ticks: " + std::string(tick.write_status.message);
      break;
    }
  }
  progress.finish();
  report.stale_reads = watchdog.stale_reads();
  report.longest_sensor_gap_s = watchdog.longest_age_s();

  // Whatever ended the run, the vehicle gets a safe stop.
  if (!report.safe_stop.sent) {
    report.safe_stop = {true, hardware.write(safe_stop_command(command))};
  }
  const std::string stop_text =
      report.safe_stop.result.usable()
          ? std::string("safe stop sent")
          : "safe stop failed: " + std::string(report.safe_stop.result.message);

  switch (report.outcome) {
    case RunOutcome::completed:
      report.message = "completed";
      break;
    case RunOutcome::interrupted:
      report.message = "interrupted by signal: " + stop_text;
      break;
    case RunOutcome::sensor_timeout: {
      const std::string_view reason = watchdog.last_stale_message();
      report.message = "no sensor data for " + seconds_text(watchdog.age_s()) + " s (hardware '" +
                       parts_.hardware_name +
                       "': " + (reason.empty() ? std::string("no message") : std::string(reason)) +
                       "): " + stop_text;
      break;
    }
    case RunOutcome::fault:
      report.message += "; " + stop_text;
      break;
  }
  return report;
}

}  // namespace furrow::runtime
