#pragma once
// The three plugin interfaces. A plugin implements hooks; the core owns the lifecycle
//   configure(params, context) -> activate() -> [tick ...] -> deactivate() -> cleanup()
// Setup hooks may allocate and fail with a message (or throw; the core turns an escaping
// exception into an error naming the instance). Tick hooks never allocate and report through
// TickStatus; they should not throw (declare them noexcept), but the interface does not
// require it so that a throw from a plugin's tick hook reaches the core, which contains it:
// the call becomes a failed status naming the instance, the hook and the exception's text.
// A noexcept hook that throws ends the process through std::terminate; the core's handler
// then still sends the safe stop through the hardware driver.

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "furrow/model/vehicle_constants.hpp"
#include "furrow/reference/reference.hpp"
#include "furrow/runtime/parameters.hpp"
#include "furrow/runtime/signals.hpp"
#include "furrow/runtime/status.hpp"

namespace furrow::runtime {

enum class PluginKind : std::uint32_t { estimator = 1, controller = 2, hardware = 3 };

std::string_view plugin_kind_name(PluginKind kind) noexcept;

/// Everything the run shares with every plugin, fixed at configure time.
struct PluginContext {
  std::string instance_name;                        ///< "estimator", "controller", "hardware".
  model::VehicleConstants vehicle{};                ///< From the config's [vehicle] table.
  double period_s = 0.2;                            ///< Control period.
  std::uint64_t seed = 0;                           ///< Run seed, for anything random.
  const reference::Reference* reference = nullptr;  ///< The run's reference; outlives plugins.
  std::filesystem::path config_directory{};         ///< For resolving relative paths.
  /// Set by SIGINT/SIGTERM; a setup hook that waits (a driver waiting for its vehicle) polls
  /// it and returns an error when it is set. Null outside `furrow run`.
  const std::atomic<bool>* stop_requested = nullptr;
};

/// One problem a plugin's `validate` hook found in its validated table: the key (dotted,
/// relative to the plugin's table; "" for the table as a whole) and what is wrong with it.
/// The core prints it at that key's file:line:col, in `furrow check` and `furrow run` alike.
struct ParameterIssue {
  std::string key;
  std::string message;
};

/// The issues as one setup error, "nmpc: horizon_s: ...; intervals: ...": for a configure()
/// that runs its own validate first (a test or a tool may configure without the core's check).
Status issues_status(std::string_view type_name, const std::vector<ParameterIssue>& issues);

class Plugin {
 public:
  virtual ~Plugin() = default;

  virtual Status configure(const ParameterSet& parameters, const PluginContext& context) = 0;
  virtual Status activate() { return Status::ok(); }
  virtual void deactivate() {}
  virtual void cleanup() {}

  /// Extra per-tick log columns (solver status, iterations, KKT residual, counters...).
  /// Called once after configure; the core prefixes them with the slot ("est_", "ctl_", "hw_").
  virtual std::vector<std::string> diagnostic_names() const { return {}; }
  /// Fills one value per diagnostic name; called after every tick.
  virtual void diagnostics(std::span<double> values) const { (void)values; }
};

class Estimator : public Plugin {
 public:
  /// Fuses the measurement y_k given the previous command u_{k-1} into an estimate of x_k, p_k.
  /// Before the first call the estimator holds no state: it initialises from `measurement`.
  virtual TickStatus feedback(const Measurement& measurement, const Command& previous_command,
                              Estimate& estimate) = 0;
  /// Work for the next tick that does not need the next measurement.
  virtual TickStatus prepare() { return TickStatus::ok(); }
};

struct ControlRequest {
  double time_s = 0.0;
  const Estimate* estimate = nullptr;
  const reference::Reference* reference = nullptr;
  const Command* previous_command = nullptr;
  /// y_k, the sample the estimate fuses: controllers read the measured actuator positions
  /// (delta^t, delta^i, HP) from it, which no estimate carries. Null when a caller has none.
  const Measurement* measurement = nullptr;
};

class Controller : public Plugin {
 public:
  /// Computes u_k from the estimate at t_k; writes only finite values within actuator bounds.
  virtual TickStatus feedback(const ControlRequest& request, Command& command) = 0;
  /// Work for t_{k+1} = time_s + period that does not need the next estimate.
  virtual TickStatus prepare(double next_time_s) {
    (void)next_time_s;
    return TickStatus::ok();
  }
};

class Hardware : public Plugin {
 public:
  /// Returns the latest measurement at time_s (s since the run started). Simulated hardware
  /// advances its plant to time_s under the last written command.
  virtual TickStatus read(double time_s, Measurement& measurement) = 0;
  virtual TickStatus write(const Command& command) = 0;
  /// Ground truth, for simulated hardware only; returns false when there is none.
  virtual bool truth(TruthSample& sample) const {
    (void)sample;
    return false;
  }
};

}  // namespace furrow::runtime
