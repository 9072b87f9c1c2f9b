#include "tick_schedule.hpp"

#include <time.h>

#include <cerrno>
#include <limits>

namespace furrow::runtime {

namespace {

/// Sleeps until `deadline` on CLOCK_MONOTONIC; a stop request (its signal interrupts the
/// sleep with EINTR) ends the wait early.
void sleep_until(LoopClock::time_point deadline, const std::atomic<bool>& stop_requested) noexcept {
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

}  // namespace

double TickSchedule::wait_for(double time_s) const noexcept {
  if (!realtime_) return std::numeric_limits<double>::quiet_NaN();
  const LoopClock::time_point scheduled = start_ + std::chrono::duration_cast<LoopClock::duration>(
                                                       std::chrono::duration<double>(time_s));
  sleep_until(scheduled, stop_requested_);
  const double late_us =
      std::chrono::duration<double, std::micro>(LoopClock::now() - scheduled).count();
  // A stop request cuts the sleep short: that tick kept no schedule to measure.
  return late_us >= 0.0 ? late_us : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace furrow::runtime
