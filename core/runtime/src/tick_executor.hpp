#pragma once
// One tick of the real-time-iteration split (DESIGN.md), phase by phase:
//   read -> [feedback half: estimator feedback -> the controller chain's feedback -> write]
//        -> [preparation half: the estimator's preparation, and the chain's (the primary's,
//            then each fallback's warm feedback and preparation), serial or on the worker]
// or, on the final tick, read -> safe stop. Each phase is timed into the TickRecord. A
// controller whose feedback fails, gives a non-finite or out-of-range command or (realtime)
// ends past its deadline is passed over for the next of the chain (controller_chain.hpp); when
// none is left, or the estimate is unusable, the hold command (hydrostat to 0, steering held)
// is written. A switch of source is ramped (bumpless_transfer.hpp). Never throws, never
// allocates.

#include <chrono>
#include <vector>

#include "bumpless_transfer.hpp"
#include "controller_chain.hpp"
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
  /// The controller's fallbacks, in order (`[controller] fallback = {...}`); may be empty.
  std::vector<ChainMember> controller_fallbacks{};
};

class TickExecutor {
 public:
  /// `worker`: runs the chain's preparation when given; null runs it after the estimator's.
  /// Sizes the chain: the only allocation, at setup.
  TickExecutor(const RunSettings& settings, TickPlugins plugins, PreparationWorker* worker);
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
  /// The chain's fallbacks' statuses of the last tick (for events.csv).
  std::span<const ChainLinkStatus> fallback_statuses() const noexcept {
    return chain_.fallback_statuses();
  }
  std::size_t chain_size() const noexcept { return chain_.size(); }

 private:
  /// The chain's preparation as a worker job; it times itself on the worker's thread.
  struct ChainPreparation {
    ControllerChain* chain = nullptr;
    const ControlRequest* request = nullptr;  ///< Null: no usable estimate this tick.
    double next_time_s = 0.0;
    TickStatus status = TickStatus::ok();
    LoopClock::time_point begin{}, end{};
    static void run(void* self) noexcept;
  };

  TickStatus write(const Command& command) noexcept;
  void estimate_phase(TickRecord& tick) noexcept;
  void control_phase(TickRecord& tick) noexcept;
  /// Whether link `link`'s command, computed between `begin` and `end`, is used.
  bool accept(TickRecord& tick, std::size_t link, LoopClock::time_point begin,
              LoopClock::time_point end) noexcept;
  /// Sets the tick's source, its command (link or hold, ramped) and the switch event.
  void use_source(TickRecord& tick, int source) noexcept;
  /// Returns when the estimator's preparation ended.
  LoopClock::time_point prepare_serial(TickRecord& tick) noexcept;
  LoopClock::time_point prepare_parallel(TickRecord& tick) noexcept;

  bool realtime_;
  double period_s_;
  double deadline_us_;
  PhaseDeadlineAction deadline_action_;
  TickPlugins plugins_;
  PreparationWorker* worker_;
  ControllerChain chain_;
  BumplessTransfer transfer_;
  ChainPreparation chain_preparation_;
  HookGuard read_guard_, write_guard_, est_feedback_guard_, est_prepare_guard_;
  int source_ = 0;  ///< The link whose command was written last tick (kHold: the hold).
  ControlRequest request_{};
  Command previous_command_;

  LoopClock::time_point start_{};
  LoopClock::time_point read_begin_{}, feedback_begin_{}, write_end_{};
  Measurement measurement_;
  Estimate estimate_;
  Command command_;
};

}  // namespace furrow::runtime
