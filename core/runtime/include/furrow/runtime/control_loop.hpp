#pragma once
// The scheduler: one tick per period with the real-time-iteration split of DESIGN.md
//   read -> estimator feedback -> controller feedback -> write, then both preparations.
// `fast` mode steps time deterministically as fast as the CPU allows; `realtime` mode ticks
// on the monotonic clock and measures jitter. Every phase is timed; a failed or non-finite
// phase is handled by the fallback (hydrostat to 0, steering held). The loop never throws.

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "furrow/runtime/csv_log_writer.hpp"
#include "furrow/runtime/plugin.hpp"
#include "furrow/runtime/run_metrics.hpp"
#include "furrow/runtime/run_settings.hpp"

namespace furrow::runtime {

enum class RunOutcome { completed, interrupted, fault };

struct PhaseTimes {
  MeanMax hw_read_us, est_feedback_us, ctl_feedback_us, hw_write_us, est_prepare_us, ctl_prepare_us,
      feedback_latency_us, tick_compute_us, jitter_us;
};

struct RunReport {
  RunOutcome outcome = RunOutcome::completed;
  std::string message;  ///< Why the run ended, for the user.
  std::uint64_t ticks = 0;
  double simulated_time_s = 0.0;
  bool tracking_from_truth = false;
  TrackingError tractor, trailer;
  PhaseTimes timing;
  std::uint64_t deadline_misses = 0;
  std::uint64_t fallbacks = 0;  ///< Ticks whose command came from the fallback.
  std::uint64_t faults = 0;     ///< Failed hardware calls.
  std::uint64_t estimator_failures = 0;
  std::uint64_t controller_failures = 0;
};

struct LoopParticipants {
  Hardware* hardware = nullptr;
  Estimator* estimator = nullptr;
  Controller* controller = nullptr;
  const reference::Reference* reference = nullptr;
  std::vector<std::string> estimator_diagnostics;  ///< Names from diagnostic_names().
  std::vector<std::string> controller_diagnostics;
  std::vector<std::string> hardware_diagnostics;
};

class ControlLoop {
 public:
  ControlLoop(RunSettings settings, LoopParticipants participants);

  /// Runs until the duration ends, `stop_requested` becomes true, or a fault ends the run.
  /// Writes `log_path` row by row. Returns an error only when the log cannot be written.
  RunReport run(const std::filesystem::path& log_path, const std::atomic<bool>& stop_requested);

  /// Columns of the log for the participants, in order (documented in docs/outputs.md).
  std::vector<LogColumn> log_columns(bool with_truth) const;

 private:
  RunSettings settings_;
  LoopParticipants parts_;
};

}  // namespace furrow::runtime
