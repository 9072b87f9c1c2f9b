#pragma once
// When each tick starts. Fast mode starts every tick at once (deterministic time); realtime
// mode sleeps on CLOCK_MONOTONIC until the tick's slot and measures how late it woke. A stop
// request cuts the sleep short so the safe stop goes out at once.

#include <atomic>

#include "tick_executor.hpp"

namespace furrow::runtime {

class TickSchedule {
 public:
  TickSchedule(bool realtime, const std::atomic<bool>& stop_requested) noexcept
      : realtime_(realtime), stop_requested_(stop_requested) {}

  void start(LoopClock::time_point start) noexcept { start_ = start; }
  /// Waits for the slot of the tick at `time_s` (s since the start). Returns the jitter in us,
  /// NaN when there is no schedule to measure (fast mode, or a stop request cut the wait).
  double wait_for(double time_s) const noexcept;

 private:
  bool realtime_;
  const std::atomic<bool>& stop_requested_;
  LoopClock::time_point start_{};
};

}  // namespace furrow::runtime
