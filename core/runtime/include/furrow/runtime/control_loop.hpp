#pragma once
// The scheduler: one tick per period with the real-time-iteration split of DESIGN.md
//   read -> estimator feedback -> controller feedback -> write, then both preparations
// (one after the other, or concurrently on a persistent worker thread).
// `fast` mode steps time deterministically as fast as the CPU allows; `realtime` mode ticks
// on the monotonic clock and measures jitter and overruns. Every phase is timed; a controller
// that fails, gives a non-finite or out-of-range command or (realtime) misses the phase
// deadline is replaced by the next of its fallback chain, and after the last by the hold
// command (hydrostat to 0, steering held). Stale sensor data beyond the timeout, a stop
// request, too many ticks without a command and an unhealthy estimator end the run with a
// safe stop written to the hardware. The loop never throws.
// Its parts live in core/runtime/src: tick_executor (the phases of one tick), loop_log (log.csv
// from one column table), loop_metrics (summary figures), run_termination (how a run ends).

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "furrow/runtime/csv_log_writer.hpp"
#include "furrow/runtime/envelope_metrics.hpp"
#include "furrow/runtime/plugin.hpp"
#include "furrow/runtime/run_events.hpp"
#include "furrow/runtime/run_metrics.hpp"
#include "furrow/runtime/run_settings.hpp"

namespace furrow::runtime {

/// too_many_fallbacks: the run went to its end, but more than run.max_fallback_share of its
/// ticks used the fallback command.
enum class RunOutcome { completed, interrupted, fault, sensor_timeout, too_many_fallbacks };

struct PhaseTimes {
  TimeDistribution hw_read_us, est_feedback_us, ctl_feedback_us, hw_write_us, est_prepare_us,
      ctl_prepare_us, prepare_us, feedback_latency_us, tick_compute_us, jitter_us;
};

/// The safe stop written when the run ended (whatever ended it).
struct SafeStopReport {
  bool sent = false;  ///< write() was called with mode safe_stop.
  TickStatus result = TickStatus::failed("not sent");
};

/// One fallback controller of the chain and the ticks its command was written.
struct FallbackTicks {
  std::string instance;  ///< "controller.fallback", "controller.fallback.fallback", ...
  std::string type;      ///< "lmpc".
  std::uint64_t ticks = 0;
};

struct RunReport {
  RunOutcome outcome = RunOutcome::completed;
  std::string message;  ///< Why the run ended, for the user.
  std::uint64_t ticks = 0;
  double simulated_time_s = 0.0;
  bool tracking_from_truth = false;
  TrackingError tractor, trailer;
  EnvelopeMetrics envelope;  ///< The operating-envelope figures (after the start, limits).
  PhaseTimes timing;
  std::uint64_t deadline_misses = 0;  ///< Ticks whose compute exceeded deadline_fraction.
  std::uint64_t overruns = 0;         ///< Ticks whose compute exceeded the whole period.
  /// Realtime ticks whose feedback phase (estimator + controller) exceeded the deadline.
  std::uint64_t phase_deadline_misses = 0;
  std::uint64_t fallbacks = 0;            ///< Ticks whose command was not the primary controller's.
  std::uint64_t primary_ticks = 0;        ///< Ticks on the primary controller's command.
  std::uint64_t hold_ticks = 0;           ///< Ticks on the hold command (no controller gave one).
  std::uint64_t controller_switches = 0;  ///< Changes of the command's source.
  std::vector<FallbackTicks> fallback_controllers;  ///< Per fallback, in chain order.
  /// Longest run of consecutive ticks the estimator reported itself unhealthy.
  std::uint64_t longest_estimator_unhealthy_ticks = 0;
  std::uint64_t faults = 0;  ///< Failed hardware calls.
  std::uint64_t estimator_failures = 0;
  std::uint64_t controller_failures = 0;
  std::uint64_t estimator_prepare_failures = 0;
  std::uint64_t controller_prepare_failures = 0;
  std::uint64_t stale_reads = 0;        ///< Reads that delivered no fresh data (non-ok).
  double longest_sensor_gap_s = 0.0;    ///< Longest time without fresh sensor data.
  bool parallel_prepare = false;        ///< The preparations ran concurrently.
  int realtime_priority_requested = 0;  ///< 0: none asked for.
  bool realtime_priority_applied = false;
  SafeStopReport safe_stop;
  EventSummary events;  ///< Non-ok statuses (events.csv), counted by kind.
};

/// A controller of the fallback chain after the primary.
struct FallbackParticipant {
  Controller* controller = nullptr;
  std::string instance;  ///< "controller.fallback", "controller.fallback.fallback", ...
  std::string type;
  /// Names from diagnostic_names(); log.csv gives them as fb<link>_<name> (fb1_ first).
  std::vector<std::string> diagnostics;
};

struct LoopParticipants {
  Hardware* hardware = nullptr;
  Estimator* estimator = nullptr;
  Controller* controller = nullptr;
  /// The controller's fallbacks, in order; empty without `[controller] fallback`.
  std::vector<FallbackParticipant> controller_fallbacks;
  const reference::Reference* reference = nullptr;
  std::string hardware_name = "hardware";          ///< The driver's type, for messages ("udp").
  std::string estimator_type, controller_type;     ///< For messages ("controller (nmpc)").
  std::vector<std::string> estimator_diagnostics;  ///< Names from diagnostic_names().
  std::vector<std::string> controller_diagnostics;
  std::vector<std::string> hardware_diagnostics;
};

/// The files a run writes as it goes (docs/outputs.md).
struct RunFiles {
  std::filesystem::path log;     ///< log.csv: one row per tick.
  std::filesystem::path events;  ///< events.csv: one row per non-ok status.
};

class ControlLoop {
 public:
  ControlLoop(RunSettings settings, LoopParticipants participants);

  /// Runs until the duration ends, `stop_requested` becomes true, the sensor data goes stale
  /// for longer than the timeout, or a fault ends the run. Writes the log row by row and each
  /// non-ok status to the events file as it happens.
  RunReport run(const RunFiles& files, const std::atomic<bool>& stop_requested);
  /// As above, with the events beside the log as `<log stem>.events.csv`.
  RunReport run(const std::filesystem::path& log_path, const std::atomic<bool>& stop_requested);

  /// Columns of the log for the participants, in order (documented in docs/outputs.md).
  std::vector<LogColumn> log_columns(bool with_truth) const;

 private:
  RunSettings settings_;
  LoopParticipants parts_;
};

}  // namespace furrow::runtime
