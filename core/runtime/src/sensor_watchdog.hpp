#pragma once
// Age of the hardware's sensor data: a read that returns a non-ok TickStatus delivered no
// fresh data. When that lasts longer than the timeout, the loop sends a safe stop and ends
// the run. Constant time, no allocation.

#include <cstdint>
#include <string_view>

#include "furrow/runtime/status.hpp"

namespace furrow::runtime {

class SensorWatchdog {
 public:
  /// `start_s`: when the run started; data is "fresh" then, so a driver that never delivers
  /// trips the watchdog `timeout_s` after the start.
  SensorWatchdog(double timeout_s, double start_s) noexcept
      : timeout_s_(timeout_s), last_fresh_s_(start_s) {}

  /// Records the read made at `now_s` (s, monotonic). Returns true when the data is older
  /// than the timeout.
  bool observe(double now_s, const TickStatus& read_status) noexcept;

  /// Seconds since the last fresh read, as of the last observe(); 0 after a fresh read.
  double age_s() const noexcept { return age_s_; }
  /// Longest age seen over the run.
  double longest_age_s() const noexcept { return longest_age_s_; }
  /// Reads that delivered no fresh data.
  std::uint64_t stale_reads() const noexcept { return stale_reads_; }
  /// The driver's message of the last stale read (a string literal; empty if none).
  std::string_view last_stale_message() const noexcept { return last_stale_message_; }
  double timeout_s() const noexcept { return timeout_s_; }

 private:
  double timeout_s_;
  double last_fresh_s_;
  double age_s_ = 0.0;
  double longest_age_s_ = 0.0;
  std::uint64_t stale_reads_ = 0;
  std::string_view last_stale_message_{};
};

}  // namespace furrow::runtime
