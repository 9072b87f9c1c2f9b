#pragma once
// One tick of the real-time-iteration split (DESIGN.md), phase by phase:
//   read -> [feedback half: estimator feedback -> controller feedback -> write]
//        -> [preparation half: both preparations, serial or on the worker thread]
// or, on the final tick, read -> safe stop. Each phase is timed into the TickRecord; a failed
// or non-finite phase, or (realtime) a feedback phase past its deadline, is replaced by the
// fallback command (hydrostat to 0, steering held). Never throws, never allocates.

#include <chrono>

#include "furrow/runtime/plugin.hpp"
#include "furrow/runtime/run_settings.hpp"
#include "hook_guard.hpp"
#include "preparation_worker.hpp"
#include "tick_record.hpp"

namespace furrow::runtime {

using LoopClock = std::chrono::steady_clock;

/// Hydrostat to zero, steering held where it was: the vehicle rolls to a stop on its line.
Command fallback_command(const Command& previous) noexcept;
/// The fallback, flagged so the driver knows the run is over.
Command safe_stop_command(const Command& previous) noexcept;

struct TickPlugins {
  Hardware* hardware = nullptr;
  Estimator* estimator = nullptr;
  Controller* controller = nullptr;
  const reference::Reference* reference = nullptr;
  /// "hardware (sim)", "estimator (ekf)", "controller (nmpc)": for contained exceptions.
  std::string_view hardware_label = "hardware", estimator_label = "estimator",
                   controller_label = "controller";
};

class TickExecutor {
 public:
  /// `worker`: runs the controller's preparation when given; null runs both in turn.
  TickExecutor(const RunSettings& settings, TickPlugins plugins,
               PreparationWorker* worker) noexcept;
  TickExecutor(const TickExecutor&) = delete;
  TickExecutor& operator=(const TickExecutor&) = delete;

  /// Starts the run's monotonic clock (realtime reads and deadlines are measured from it).
  void start(LoopClock::time_point start) noexcept { start_ = start; }

  /// Reads the hardware at tick.time_s into the measurement.
  void read(TickRecord& tick) noexcept;
  /// Estimator feedback -> controller feedback -> (fallback) -> write.
  void feedback_half(TickRecord& tick) noexcept;
  /// Both preparations for t_{k+1}, then the tick's totals (latency, compute, overrun).
  void preparation_half(TickRecord& tick) noexcept;
  /// The final tick: no estimation or control, the safe stop is this tick's command.
  void safe_stop_tick(TickRecord& tick) noexcept;
  /// A safe stop outside any tick (the run ended without a final tick).
  TickStatus send_safe_stop() noexcept;

  const Measurement& measurement() const noexcept { return measurement_; }
  const Estimate& estimate() const noexcept { return estimate_; }
  /// u_{k-1} before the feedback half, u_k after it.
  const Command& command() const noexcept { return command_; }

 private:
  /// The controller's preparation as a worker job; it times itself on the worker's thread.
  struct ControllerPreparation {
    Controller* controller = nullptr;
    HookGuard* guard = nullptr;
    double next_time_s = 0.0;
    TickStatus status = TickStatus::ok();
    LoopClock::time_point begin{}, end{};
    static void run(void* self) noexcept;
  };

  TickStatus write(const Command& command) noexcept;
  void estimate_phase(TickRecord& tick) noexcept;
  void control_phase(TickRecord& tick, const Command& previous) noexcept;
  /// Returns when the estimator's preparation ended.
  LoopClock::time_point prepare_serial(TickRecord& tick) noexcept;
  LoopClock::time_point prepare_parallel(TickRecord& tick) noexcept;

  bool realtime_;
  double period_s_;
  double deadline_us_;
  PhaseDeadlineAction deadline_action_;
  TickPlugins plugins_;
  PreparationWorker* worker_;
  ControllerPreparation controller_preparation_;
  HookGuard read_guard_, write_guard_, est_feedback_guard_, est_prepare_guard_, ctl_feedback_guard_,
      ctl_prepare_guard_;

  LoopClock::time_point start_{};
  LoopClock::time_point read_begin_{}, feedback_begin_{}, write_end_{};
  Measurement measurement_;
  Estimate estimate_;
  Command command_;
};

}  // namespace furrow::runtime
