#include "run_termination.hpp"

#include <algorithm>
#include <cstdio>

namespace furrow::runtime {

namespace {

/// Shortest text of a duration up to 3 significant digits ("1.2", "0.05").
std::string seconds_text(double seconds) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", seconds);
  return buffer;
}

}  // namespace

bool RunTermination::final_tick_due(bool sensor_timed_out, bool stop_requested,
                                    RunReport& report) noexcept {
  if (!sensor_timed_out && !stop_requested) return false;
  report.outcome = sensor_timed_out ? RunOutcome::sensor_timeout : RunOutcome::interrupted;
  return true;
}

bool RunTermination::ends_after(const TickRecord& tick, RunReport& report) {
  consecutive_write_faults_ = tick.write_status.usable() ? 0 : consecutive_write_faults_ + 1;
  if (report.safe_stop.sent) return true;  // The final tick.
  if (ends_without_command(tick, report)) return true;
  if (ends_on_unhealthy_estimator(tick, report)) return true;
  if (consecutive_write_faults_ < fault_tolerance_ticks_) return false;
  report.outcome = RunOutcome::fault;
  report.message = "hardware write failed on " + std::to_string(consecutive_write_faults_) +
                   " consecutive ticks: " + std::string(tick.write_status.message);
  return true;
}

bool RunTermination::ends_without_command(const TickRecord& tick, RunReport& report) {
  // Ticks without fresh data belong to the sensor watchdog (run.sensor_timeout_s).
  const bool failed = tick.control_ran && tick.read_status.usable() && tick.held;
  consecutive_failures_ = failed ? consecutive_failures_ + 1 : 0;
  if (consecutive_failures_ < max_consecutive_failures_) return false;
  const bool estimator_failed = !tick.est_status.usable();
  const TickStatus& cause = estimator_failed ? tick.est_status : tick.ctl_status;
  const std::string why =
      cause.usable() ? std::string("feedback phase past its deadline") : std::string(cause.message);
  report.outcome = RunOutcome::fault;
  report.message = "no usable command on " + std::to_string(consecutive_failures_) +
                   " consecutive ticks (run.max_consecutive_failures; last: " +
                   (estimator_failed ? "estimator: " : "controller: ") + why + ")";
  return true;
}

bool RunTermination::ends_on_unhealthy_estimator(const TickRecord& tick, RunReport& report) {
  // A tick without fresh data did not ask the estimator: it neither counts nor resets.
  if (!tick.control_ran || !tick.read_status.usable()) return false;
  consecutive_unhealthy_ = tick.estimator_unhealthy ? consecutive_unhealthy_ + 1 : 0;
  report.longest_estimator_unhealthy_ticks =
      std::max(report.longest_estimator_unhealthy_ticks, consecutive_unhealthy_);
  if (estimator_unhealthy_ticks_ == 0 || consecutive_unhealthy_ < estimator_unhealthy_ticks_) {
    return false;
  }
  report.outcome = RunOutcome::fault;
  report.message = "estimator unhealthy on " + std::to_string(consecutive_unhealthy_) +
                   " consecutive ticks (run.estimator_unhealthy_ticks; last: " +
                   std::string(tick.est_status.message) + ")";
  return true;
}

void RunTermination::judge_fallback_share(RunReport& report) const {
  if (report.outcome != RunOutcome::completed || report.ticks == 0) return;
  const double share = static_cast<double>(report.fallbacks) / static_cast<double>(report.ticks);
  if (share <= max_fallback_share_) return;
  char text[160];
  std::snprintf(text, sizeof text,
                "%llu of %llu ticks (%.1f %%) used the fallback command, more than "
                "run.max_fallback_share = %.3g",
                static_cast<unsigned long long>(report.fallbacks),
                static_cast<unsigned long long>(report.ticks), 100.0 * share, max_fallback_share_);
  report.outcome = RunOutcome::too_many_fallbacks;
  report.message = text;
}

std::string RunTermination::sensor_timeout_text(const SensorWatchdog& watchdog) const {
  const std::string_view reason = watchdog.last_stale_message();
  return "no sensor data for " + seconds_text(watchdog.age_s()) + " s (hardware '" +
         hardware_name_ +
         "': " + (reason.empty() ? std::string("no message") : std::string(reason)) + ")";
}

void RunTermination::finish(RunReport& report, TickExecutor& executor,
                            const SensorWatchdog& watchdog) const {
  if (!report.safe_stop.sent) report.safe_stop = {true, executor.send_safe_stop()};
  judge_fallback_share(report);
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
    case RunOutcome::sensor_timeout:
      report.message = sensor_timeout_text(watchdog) + ": " + stop_text;
      break;
    case RunOutcome::fault:
    case RunOutcome::too_many_fallbacks:
      report.message += "; " + stop_text;
      break;
  }
}

}  // namespace furrow::runtime
