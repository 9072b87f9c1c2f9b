#pragma once
// What one tick did (statuses, flags, phase times) and everything it produced, shared by the
// tick executor that fills it, the run metrics that count it and the log row that prints it.
// Fixed-size: passing them around never allocates.

#include <limits>
#include <string_view>

#include "furrow/reference/reference.hpp"
#include "furrow/runtime/signals.hpp"
#include "furrow/runtime/status.hpp"

namespace furrow::runtime {

/// One tick's outcome. NaN marks a phase that did not run.
struct TickRecord {
  static constexpr double kNotRun = std::numeric_limits<double>::quiet_NaN();

  double time_s = 0.0;
  TickStatus read_status = TickStatus::ok();
  TickStatus write_status = TickStatus::ok();
  bool control_ran = false;  ///< False on the final (safe-stop) tick.
  TickStatus est_status = TickStatus::ok();
  TickStatus ctl_status = TickStatus::ok();
  TickStatus est_prepare_status = TickStatus::ok();
  TickStatus ctl_prepare_status = TickStatus::ok();
  /// diagnostics() and truth() of the slots, after the tick (failed only when one threw).
  TickStatus est_diagnostics_status = TickStatus::ok();
  TickStatus ctl_diagnostics_status = TickStatus::ok();
  TickStatus hw_diagnostics_status = TickStatus::ok();
  TickStatus truth_status = TickStatus::ok();
  /// The command's source: 0 the primary controller, k its k-th fallback, -1 the hold command.
  int command_source = 0;
  bool fell_back = false;       ///< Not the primary's command (a fallback's or the hold).
  bool held = false;            ///< The hold command: no controller of the chain gave one.
  bool command_ramped = false;  ///< The steering was ramped after a switch (bumpless).
  /// Degraded with the switch's text when the source changed this tick, else ok.
  TickStatus controller_switch = TickStatus::ok();
  /// The estimator reported itself unhealthy (run.estimator_unhealthy_ticks).
  bool estimator_unhealthy = false;
  bool overran = false;
  bool deadline_missed = false;
  bool phase_deadline_missed = false;
  /// Seconds since the run started when the read began: monotonic clock in realtime, the tick
  /// clock in fast mode (deterministic).
  double read_clock_s = 0.0;
  double read_us = kNotRun, est_feedback_us = kNotRun, ctl_feedback_us = kNotRun,
         write_us = kNotRun, est_prepare_us = kNotRun, ctl_prepare_us = kNotRun,
         prepare_us = kNotRun, latency_us = kNotRun, compute_us = kNotRun, jitter_us = kNotRun,
         sensor_age_s = kNotRun;
};

/// What one fallback controller's hooks returned on a tick (ok: not run, or fine), for
/// events.csv.
struct ChainLinkStatus {
  std::string_view instance;  ///< "controller.fallback", "controller.fallback.fallback", ...
  TickStatus feedback = TickStatus::ok();
  TickStatus prepare = TickStatus::ok();
};

/// Euclidean distance of each body to its reference at the same time (paper Sec. V); NaN when
/// nothing was measured.
struct BodyErrors {
  double tractor_m = TickRecord::kNotRun;
  double trailer_m = TickRecord::kNotRun;
};

/// Everything a finished tick produced: what the run metrics and the log row are made of.
struct TickSample {
  const TickRecord& tick;
  const reference::ReferencePoint& ref;
  const Measurement& measurement;
  const Estimate& estimate;
  const Command& command;              ///< The command written this tick.
  const TruthSample* truth = nullptr;  ///< Null when the driver has no ground truth.
  BodyErrors error{};
};

/// From the truth in simulation (`from_truth`), otherwise from a usable GNSS measurement.
BodyErrors body_errors(bool from_truth, const TruthSample* truth, const TickRecord& tick,
                       const Measurement& measurement,
                       const reference::ReferencePoint& ref) noexcept;

}  // namespace furrow::runtime
