#pragma once
// The run's figures for summary.json, accumulated tick by tick from finished TickSamples:
// status counters, phase times, tracking error and the operating-envelope figures. Constant time,
// never allocates.

#include "furrow/runtime/control_loop.hpp"
#include "tick_record.hpp"

namespace furrow::runtime {

class LoopMetrics {
 public:
  /// Accumulates into `report`, which must outlive this object.
  explicit LoopMetrics(RunReport& report) noexcept : report_(report) {}

  /// Every finished tick's sample goes here (the loop's one call per tick).
  void add(const TickSample& sample) noexcept;

 private:
  void count_statuses(const TickRecord& tick) noexcept;
  void add_timing(const TickRecord& tick) noexcept;
  void add_tracking(const TickSample& sample) noexcept;
  /// The operating-envelope figures (envelope_metrics.hpp).
  void add_envelope(const TickSample& sample) noexcept;

  RunReport& report_;
};

}  // namespace furrow::runtime
