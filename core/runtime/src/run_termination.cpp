#include "run_termination.hpp"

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
  if (consecutive_write_faults_ < fault_tolerance_ticks_) return false;
  report.outcome = RunOutcome::fault;
  report.message = "hardware write failed on " + std::to_string(consecutive_write_faults_) +
                   " consecutive ticks: " + std::string(tick.write_status.message);
  return true;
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
      report.message += "; " + stop_text;
      break;
  }
}

}  // namespace furrow::runtime
