#pragma once
// SIGINT/SIGTERM as a stop request: while a StopSignals lives, either signal sets a flag that
// the control loop (furrow run) or the sweep's scheduler (furrow sweep) polls; the previous
// handlers come back when it is destroyed.

#include <signal.h>

#include <atomic>

namespace furrow::runtime {

class StopSignals {
 public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  /// True once a signal arrived.
  const std::atomic<bool>& requested() const noexcept;

 private:
  struct sigaction previous_int_ {};
  struct sigaction previous_term_ {};
};

}  // namespace furrow::runtime
