#pragma once
// When and how a run ends: a stop request or stale sensor data makes the next tick the final
// (safe-stop) tick; consecutive failed writes, consecutive ticks without a usable command
// (the hold command: no controller of the chain gave one), or consecutive ticks on which the
// estimator reported itself unhealthy end the run with a fault; a completed run with too large a
// share of fallback ticks is flagged; whatever ended it, the vehicle gets a safe stop and the
// report a message.

#include <cstdint>
#include <string>

#include "furrow/runtime/control_loop.hpp"
#include "sensor_watchdog.hpp"
#include "tick_executor.hpp"

namespace furrow::runtime {

class RunTermination {
 public:
  RunTermination(const RunSettings& settings, std::string hardware_name)
      : fault_tolerance_ticks_(settings.fault_tolerance_ticks),
        max_consecutive_failures_(settings.max_consecutive_failures),
        max_fallback_share_(settings.max_fallback_share),
        estimator_unhealthy_ticks_(settings.estimator_unhealthy_ticks),
        hardware_name_(std::move(hardware_name)) {}

  /// Whether this tick must be the final one; records why in the report's outcome.
  bool final_tick_due(bool sensor_timed_out, bool stop_requested, RunReport& report) noexcept;
  /// After a tick was logged: whether the run ends here (final tick, or too many failed
  /// writes or ticks without a usable command: a fault with its message).
  bool ends_after(const TickRecord& tick, RunReport& report);
  /// Sends the safe stop unless a tick did, and writes the report's message.
  void finish(RunReport& report, TickExecutor& executor, const SensorWatchdog& watchdog) const;

 private:
  std::string sensor_timeout_text(const SensorWatchdog& watchdog) const;
  /// A completed run above the fallback share becomes too_many_fallbacks.
  void judge_fallback_share(RunReport& report) const;
  bool ends_without_command(const TickRecord& tick, RunReport& report);
  bool ends_on_unhealthy_estimator(const TickRecord& tick, RunReport& report);

  std::uint64_t fault_tolerance_ticks_;
  std::uint64_t max_consecutive_failures_;
  double max_fallback_share_;
  std::uint64_t estimator_unhealthy_ticks_;
  std::string hardware_name_;
  std::uint64_t consecutive_write_faults_ = 0;
  std::uint64_t consecutive_failures_ = 0;
  std::uint64_t consecutive_unhealthy_ = 0;
};

}  // namespace furrow::runtime
