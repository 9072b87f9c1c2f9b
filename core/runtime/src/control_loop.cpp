#include "furrow/runtime/control_loop.hpp"

#include <time.h>

#include <chrono>
#include <cmath>
#include <limits>

#include "furrow/runtime/progress_bar.hpp"

namespace furrow::runtime {

namespace {

using Clock = std::chrono::steady_clock;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double microseconds_between(Clock::time_point begin, Clock::time_point end) noexcept {
  return std::chrono::duration<double, std::micro>(end - begin).count();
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

void sleep_until(Clock::time_point deadline) noexcept {
  const auto since_epoch = deadline.time_since_epoch();
  timespec target{};
  target.tv_sec =
      static_cast<time_t>(std::chrono::duration_cast<std::chrono::seconds>(since_epoch).count());
  target.tv_nsec = static_cast<long>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(since_epoch).count() % 1'000'000'000);
  // steady_clock is CLOCK_MONOTONIC with libstdc++ on Linux.
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &target, nullptr) == EINTR) {
  }
}

/// Indices of the fixed columns, resolved once so the tick only does array stores.
struct ColumnIndex {
  std::size_t t, segment, ref, meas, est_state, est_param, cmd, cmd_mode, est_result, ctl_result,
      hw_result, fallback, est_prepare, est_feedback, ctl_prepare, ctl_feedback, hw_read, hw_write,
      latency, compute, jitter, err_tractor, err_trailer, est_diag, ctl_diag, hw_diag, truth_state,
      truth_param;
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
  add("feedback_latency_us");
  add("tick_compute_us");
  add("jitter_us");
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

  const double period_s = settings_.period_s;
  const double duration_s =
      settings_.duration_s > 0.0 ? settings_.duration_s : reference.duration_s();
  // Ticks at t = 0, period, ..., up to and including the duration.
  const auto tick_count = static_cast<std::uint64_t>(std::floor(duration_s / period_s + 1e-9)) + 1;
  const double deadline_us = settings_.deadline_fraction * period_s * 1e6;

  std::vector<double> est_diag(parts_.estimator_diagnostics.size(), kNaN);
  std::vector<double> ctl_diag(parts_.controller_diagnostics.size(), kNaN);
  std::vector<double> hw_diag(parts_.hardware_diagnostics.size(), kNaN);

  CsvLogWriter log;
  ColumnIndex col{};
  bool log_open = false;

  ProgressBar progress(settings_.progress, tick_count);

  Measurement measurement;
  Estimate estimate;
  Command command;  // u_{k-1}, then u_k
  TruthSample truth;
  std::uint64_t consecutive_faults = 0;

  const Clock::time_point start = Clock::now();
  for (std::uint64_t k = 0; k < tick_count; ++k) {
    if (stop_requested.load(std::memory_order_relaxed)) {
      report.outcome = RunOutcome::interrupted;
      report.message = "interrupted by signal";
      break;
    }
    const double time_s = static_cast<double>(k) * period_s;
    double jitter_us = kNaN;
    if (settings_.mode == ClockMode::realtime) {
      const Clock::time_point scheduled = start + std::chrono::duration_cast<Clock::duration>(
                                                      std::chrono::duration<double>(time_s));
      sleep_until(scheduled);
      jitter_us = microseconds_between(scheduled, Clock::now());
      report.timing.jitter_us.add(jitter_us);
    }

    // Feedback half of the tick: read -> estimate -> control -> write.
    const Clock::time_point t_read = Clock::now();
    const TickStatus read_status = hardware.read(time_s, measurement);
    const Clock::time_point t_est = Clock::now();

    TickStatus est_status = TickStatus::failed("not run: no measurement");
    if (read_status.usable()) {
      est_status = estimator.feedback(measurement, command, estimate);
      if (est_status.usable() && !all_finite(estimate)) {
        est_status = TickStatus::failed("non-finite estimate");
      }
    }
    const Clock::time_point t_ctl = Clock::now();

    const Command previous_command = command;
    TickStatus ctl_status = TickStatus::failed("not run: no estimate");
    if (est_status.usable()) {
      const ControlRequest request{time_s, &estimate, &reference, &previous_command};
      ctl_status = controller.feedback(request, command);
      if (ctl_status.usable() && !command.input.allFinite()) {
        ctl_status = TickStatus::failed("non-finite command");
      }
    }
    const bool fell_back = !ctl_status.usable();
    if (fell_back) {
      command = fallback_command(previous_command);
      ++report.fallbacks;
    }
    const Clock::time_point t_write = Clock::now();
    const TickStatus write_status = hardware.write(command);
    const Clock::time_point t_prepare = Clock::now();

    // Preparation half: everything for t_{k+1} that does not need y_{k+1}.
    const TickStatus est_prepare_status = estimator.prepare();
    const Clock::time_point t_ctl_prepare = Clock::now();
    const TickStatus ctl_prepare_status = controller.prepare(time_s + period_s);
    const Clock::time_point t_done = Clock::now();
    (void)est_prepare_status;
    (void)ctl_prepare_status;

    if (!est_status.usable()) ++report.estimator_failures;
    if (!ctl_status.usable() && est_status.usable()) ++report.controller_failures;
    const bool hardware_fault = !read_status.usable() || !write_status.usable();
    if (hardware_fault) {
      ++report.faults;
      ++consecutive_faults;
    } else {
      consecutive_faults = 0;
    }

    const double read_us = microseconds_between(t_read, t_est);
    const double est_feedback_us = microseconds_between(t_est, t_ctl);
    const double ctl_feedback_us = microseconds_between(t_ctl, t_write);
    const double write_us = microseconds_between(t_write, t_prepare);
    const double est_prepare_us = microseconds_between(t_prepare, t_ctl_prepare);
    const double ctl_prepare_us = microseconds_between(t_ctl_prepare, t_done);
    const double latency_us = microseconds_between(t_read, t_prepare);
    const double compute_us = microseconds_between(t_read, t_done);
    report.timing.hw_read_us.add(read_us);
    report.timing.est_feedback_us.add(est_feedback_us);
    report.timing.ctl_feedback_us.add(ctl_feedback_us);
    report.timing.hw_write_us.add(write_us);
    report.timing.est_prepare_us.add(est_prepare_us);
    report.timing.ctl_prepare_us.add(ctl_prepare_us);
    report.timing.feedback_latency_us.add(latency_us);
    report.timing.tick_compute_us.add(compute_us);
    if (compute_us > deadline_us) ++report.deadline_misses;

    const reference::ReferencePoint ref = reference.at(time_s);
    const bool has_truth = hardware.truth(truth);

    if (!log_open) {
      // The header is fixed after the first read, when the driver knows whether it has truth.
      report.tracking_from_truth = has_truth;
      std::vector<LogColumn> columns = log_columns(has_truth);
      const Status opened = log.open(log_path, std::move(columns));
      if (!opened) {
        report.outcome = RunOutcome::fault;
        report.message = opened.message();
        break;
      }
      auto at = [&](std::string_view name) { return log.index_of(name); };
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
      col.latency = at("feedback_latency_us");
      col.compute = at("tick_compute_us");
      col.jitter = at("jitter_us");
      col.err_tractor = at("err_tractor_m");
      col.err_trailer = at("err_trailer_m");
      col.est_diag = col.err_trailer + 1;
      col.ctl_diag = col.est_diag + est_diag.size();
      col.hw_diag = col.ctl_diag + ctl_diag.size();
      col.truth_state = has_truth ? at("true_xt") : CsvLogWriter::npos;
      col.truth_param = has_truth ? at("true_mu") : CsvLogWriter::npos;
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
    } else if (!report.tracking_from_truth && read_status.usable() && measurement.gnss_valid()) {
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
    if (read_status.usable()) {
      for (int i = 0; i < model::kOutputSize; ++i) {
        if (measurement.valid[i]) log.set(col.meas + i, measurement.values(i));
      }
    }
    if (est_status.usable()) {
      for (int i = 0; i < model::kStateSize; ++i) log.set(col.est_state + i, estimate.state(i));
      for (int i = 0; i < model::kParameterSize; ++i) {
        log.set(col.est_param + i, estimate.parameters(i));
      }
    }
    for (int i = 0; i < model::kInputSize; ++i) log.set(col.cmd + i, command.input(i));
    log.set(col.cmd_mode, static_cast<double>(command.mode));
    log.set(col.est_result, static_cast<double>(est_status.code));
    log.set(col.ctl_result, static_cast<double>(ctl_status.code));
    log.set(col.hw_result, static_cast<double>(std::max(read_status.code, write_status.code)));
    log.set(col.fallback, fell_back ? 1.0 : 0.0);
    log.set(col.est_prepare, est_prepare_us);
    log.set(col.est_feedback, est_feedback_us);
    log.set(col.ctl_prepare, ctl_prepare_us);
    log.set(col.ctl_feedback, ctl_feedback_us);
    log.set(col.hw_read, read_us);
    log.set(col.hw_write, write_us);
    log.set(col.latency, latency_us);
    log.set(col.compute, compute_us);
    log.set(col.jitter, jitter_us);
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

    if (consecutive_faults >= settings_.fault_tolerance_ticks) {
      report.outcome = RunOutcome::fault;
      report.message =
          std::string("hardware (") + std::string(!read_status.usable() ? "read" : "write") +
          ") failed on " + std::to_string(consecutive_faults) + " consecutive ticks: " +
          std::string(!read_status.usable() ? read_status.message : write_status.message);
      break;
    }
  }
  progress.finish();

  // Whatever ended the run, the vehicle gets a safe stop.
  Command stop = fallback_command(command);
  stop.mode = CommandMode::safe_stop;
  (void)hardware.write(stop);

  if (report.outcome == RunOutcome::completed) {
    report.message = "completed";
  }
  return report;
}

}  // namespace furrow::runtime
