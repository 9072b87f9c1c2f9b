#pragma once
// When and how a run ends: a stop request or stale sensor data makes the next tick the final
// (safe-stop) tick; consecutive failed writes end the run with a fault; whatever ended it, the
// vehicle gets a safe stop and the report a message for the user.

#include <cstdint>
#include <string>

#include "furrow/runtime/control_loop.hpp"
#include "sensor_watchdog.hpp"
#include "tick_executor.hpp"

namespace furrow::runtime {

class RunTermination {
 public:
  RunTermination(std::uint64_t fault_tolerance_ticks, std::string hardware_name)
      : fault_tolerance_ticks_(fault_tolerance_ticks), hardware_name_(std::move(hardware_name)) {}

  /// Whether this tick must be the final one; records why in the report's outcome.
  bool final_tick_due(bool sensor_timed_out, bool stop_requested, RunReport& report) noexcept;
  /// After a tick was logged: whether the run ends here (final tick, or too many failed
  /// writes: a fault with its message).
  bool ends_after(const TickRecord& tick, RunReport& report);
  /// Sends the safe stop unless a tick did, and writes the report's message.
  void finish(RunReport& report, TickExecutor& executor, const SensorWatchdog& watchdog) const;

 private:
  std::string sensor_timeout_text(const SensorWatchdog& watchdog) const;

  std::uint64_t fault_tolerance_ticks_;
  std::string hardware_name_;
  std::uint64_t consecutive_write_faults_ = 0;
};

}  // namespace furrow::runtime
