#include "run_command.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <iostream>
#include <optional>

#include "compare_command.hpp"
#include "furrow/runtime/cli.hpp"
#include "furrow/runtime/control_loop.hpp"
#include "furrow/runtime/managed_plugin.hpp"
#include "furrow/runtime/run_assembly.hpp"
#include "furrow/runtime/run_summary.hpp"
#include "hook_guard.hpp"
#include "run_directory.hpp"
#include "stop_signals.hpp"

namespace furrow::runtime {

namespace {

/// Upper bound of one log cell: the shortest round-trip text of a double and its comma.
constexpr std::uint64_t kLogCellBytes = 25;
/// Logs up to this size are reserved on disk before the first command; beyond it, only the
/// free space is checked (a reservation of tens of GB would itself take long).
constexpr std::uint64_t kMaxReservedLogBytes = 1ull << 30;
constexpr std::uint64_t kSummaryReserveBytes = 64 * 1024;

template <class Interface>
LoadResult<ManagedPlugin<Interface>> instantiate(const PluginSlot& slot) {
  auto created = create_instance<Interface>(slot.library);
  if (!created) return created.error();
  return ManagedPlugin<Interface>(std::move(created.value()), slot.instance_name, slot.type);
}

struct RunPlugins {
  ManagedPlugin<Hardware> hardware;
  ManagedPlugin<Estimator> estimator;
  ManagedPlugin<Controller> controller;
  std::vector<ManagedPlugin<Controller>> controller_fallbacks;  ///< In chain order.

  /// A deactivate or cleanup that threw or failed is contained there and only warned about.
  void shutdown() {
    auto warn = [](const Status& stopped) {
      if (!stopped) std::cerr << "furrow: warning: " << stopped.message() << "\n";
    };
    for (auto fallback = controller_fallbacks.rbegin(); fallback != controller_fallbacks.rend();
         ++fallback) {
      warn(fallback->shutdown());
    }
    for (const Status& stopped :
         {controller.shutdown(), estimator.shutdown(), hardware.shutdown()}) {
      warn(stopped);
    }
  }
};

/// The fallback controllers, created in chain order; false (and says why) when one fails.
bool create_fallbacks(const AssembledRun& run, RunPlugins& plugins) {
  for (const PluginSlot& slot : run.controller_fallbacks) {
    auto created = instantiate<Controller>(slot);
    if (!created) {
      std::cerr << "furrow: " << created.error().message << "\n";
      return false;
    }
    plugins.controller_fallbacks.push_back(std::move(created.value()));
  }
  return true;
}

std::optional<RunPlugins> create_plugins(const AssembledRun& run) {
  auto hardware = instantiate<Hardware>(run.hardware);
  auto estimator = instantiate<Estimator>(run.estimator);
  auto controller = instantiate<Controller>(run.controller);
  for (const LoadError* error :
       {hardware ? nullptr : &hardware.error(), estimator ? nullptr : &estimator.error(),
        controller ? nullptr : &controller.error()}) {
    if (error) {
      std::cerr << "furrow: " << error->message << "\n";
      return std::nullopt;
    }
  }
  RunPlugins plugins{
      std::move(hardware.value()), std::move(estimator.value()), std::move(controller.value()), {}};
  if (!create_fallbacks(run, plugins)) return std::nullopt;
  return plugins;
}

bool configure_plugins(RunPlugins& plugins, const AssembledRun& run,
                       const std::atomic<bool>& stop_requested) {
  auto configure = [&](auto& managed, const PluginSlot& slot) {
    PluginContext context = plugin_context(run, slot);
    context.stop_requested = &stop_requested;
    const Status status = managed.configure(slot.parameters, context);
    if (!status) std::cerr << "furrow: " << status.message() << "\n";
    return static_cast<bool>(status);
  };
  if (!configure(plugins.hardware, run.hardware) || !configure(plugins.estimator, run.estimator) ||
      !configure(plugins.controller, run.controller)) {
    return false;
  }
  for (std::size_t i = 0; i < run.controller_fallbacks.size(); ++i) {
    if (!configure(plugins.controller_fallbacks[i], run.controller_fallbacks[i])) return false;
  }
  return true;
}

/// In order, stopping at the first that fails (or at a stop request).
Status activate_plugins(RunPlugins& plugins, const std::atomic<bool>& stop_requested) {
  Status status = plugins.hardware.activate();
  if (status && !stop_requested.load()) status = plugins.estimator.activate();
  if (status && !stop_requested.load()) status = plugins.controller.activate();
  for (auto& fallback : plugins.controller_fallbacks) {
    if (status && !stop_requested.load()) status = fallback.activate();
  }
  return status;
}

LoopParticipants participants_of(RunPlugins& plugins, const AssembledRun& run,
                                 const reference::Reference& reference) {
  LoopParticipants participants;
  participants.hardware = &plugins.hardware.get();
  participants.estimator = &plugins.estimator.get();
  participants.controller = &plugins.controller.get();
  for (std::size_t i = 0; i < run.controller_fallbacks.size(); ++i) {
    Controller& fallback = plugins.controller_fallbacks[i].get();
    participants.controller_fallbacks.push_back(
        {&fallback, run.controller_fallbacks[i].instance_name, run.controller_fallbacks[i].type,
         fallback.diagnostic_names()});
  }
  participants.reference = &reference;
  participants.hardware_name = run.hardware.type;
  participants.estimator_type = run.estimator.type;
  participants.controller_type = run.controller.type;
  participants.hardware_diagnostics = plugins.hardware.get().diagnostic_names();
  participants.estimator_diagnostics = plugins.estimator.get().diagnostic_names();
  participants.controller_diagnostics = plugins.controller.get().diagnostic_names();
  return participants;
}

/// Ticks at t = 0, period, ..., up to and including the duration (as the loop runs them).
std::uint64_t planned_ticks(const RunSettings& settings, const reference::Reference& reference) {
  const double duration_s =
      settings.duration_s > 0.0 ? settings.duration_s : reference.duration_s();
  return static_cast<std::uint64_t>(std::floor(duration_s / settings.period_s + 1e-9)) + 1;
}

/// False (and says why) when the disk cannot take the log; warns about a log of many GB.
bool log_fits(const RunDirectory& directory, std::uint64_t log_bytes) {
  const std::optional<std::uint64_t> free = directory.free_bytes();
  const std::string where = directory.path().string() + ": ";
  if (free && *free < log_bytes + kSummaryReserveBytes) {
    std::cerr << "furrow: " << where << "the log of this run may take up to "
              << byte_count_text(log_bytes) << " (run.duration_s / run.period_s ticks), but only "
              << byte_count_text(*free) << " is free\n";
    return false;
  }
  if (log_bytes > kMaxReservedLogBytes) {
    std::cerr << "furrow: warning: " << where << "the log of this run may take up to "
              << byte_count_text(log_bytes) << "\n";
  }
  return true;
}

/// The output directory, made, with the log's and the summary's disk space claimed and the
/// merged configuration written: everything that can fail on the disk fails here, before the
/// first command. Prints why and returns the exit code when it fails.
std::optional<RunDirectory> prepare_outputs(const RunCommandOptions& options,
                                            const AssembledRun& run, std::uint64_t log_bytes,
                                            int& exit_code) {
  RunDirectoryRequest request;
  request.is_default = options.output_directory.empty();
  request.path = request.is_default ? std::filesystem::path("runs") / options.config_path.stem()
                                    : options.output_directory;
  request.force = options.force;
  RunDirectoryError error;
  std::optional<RunDirectory> directory = RunDirectory::prepare(request, error);
  if (!directory) {
    std::cerr << "furrow: " << error.message << "\n";
    exit_code = error.exit_code;
    return std::nullopt;
  }
  if (!log_fits(*directory, log_bytes)) {
    exit_code = kExitRuntimeFault;
    return std::nullopt;
  }
  const std::string config_text =
      "# Merged configuration of this run (scenario, file and --set overrides).\n" +
      run.document->to_toml();
  Status status = write_file_atomically(directory->file("config.toml"), config_text);
  if (status) {
    status = directory->create_reserved("log.csv", std::min(log_bytes, kMaxReservedLogBytes));
  }
  if (status) status = directory->create_reserved("summary.json.tmp", kSummaryReserveBytes);
  if (!status) {
    std::cerr << "furrow: " << status.message() << "\n";
    exit_code = kExitRuntimeFault;
    return std::nullopt;
  }
  return directory;
}

RunIdentity identity_of(const RunCommandOptions& options, const AssembledRun& run) {
  RunIdentity identity;
  identity.config_path = options.config_path.string();
  identity.estimator_type = run.estimator.type;
  identity.controller_type = run.controller.type;
  identity.hardware_type = run.hardware.type;
  identity.period_s = run.run.period_s;
  identity.mode = run.run.mode == ClockMode::realtime ? "realtime" : "fast";
  identity.seed = run.run.seed;
  return identity;
}

int exit_code_of(const RunReport& report) {
  switch (report.outcome) {
    case RunOutcome::completed:
      return kExitOk;
    case RunOutcome::interrupted:
      return kExitInterrupted;
    case RunOutcome::sensor_timeout:
      return kExitSensorTimeout;
    case RunOutcome::too_many_fallbacks:
      return kExitTooManyFallbacks;
    case RunOutcome::fault:
      break;
  }
  return kExitRuntimeFault;
}

/// A signal before the first tick (during a driver's wait for the vehicle, say): the vehicle
/// has had no command from this run; it still gets the safe stop when its driver is set up.
/// `guard` holds the text of a contained exception, so it outlives the report.
RunReport interrupted_before_first_tick(RunPlugins& plugins, HookGuard& guard) {
  RunReport report;
  report.outcome = RunOutcome::interrupted;
  std::string stop_text = "no command was sent";
  const LifecycleState driver = plugins.hardware.state();
  if (driver == LifecycleState::active || driver == LifecycleState::inactive) {
    Command stop;
    stop.mode = CommandMode::safe_stop;
    // Guarded like every tick hook: a driver that throws here still leaves a summary.
    report.safe_stop = {true, guard.call([&] { return plugins.hardware.get().write(stop); })};
    stop_text = report.safe_stop.result.usable()
                    ? std::string("safe stop sent")
                    : "safe stop failed: " + std::string(report.safe_stop.result.message);
  }
  report.message = "interrupted by signal during start-up: " + stop_text;
  return report;
}

/// summary.json (last, by rename), the result table, and the exit code.
int finish_run(const RunCommandOptions& options, const RunDirectory& directory,
               const RunIdentity& identity, const RunReport& report, RunRecord* record) {
  const int exit_code = exit_code_of(report);
  const Status written =
      write_summary_json(directory.file("summary.json"), identity, report, exit_code);
  if (!written) std::cerr << "furrow: " << written.message() << "\n";
  if (!options.quiet) {
    print_result_table(std::cout, identity, report);
    std::cout << "\n  log: " << directory.file("log.csv").string()
              << "\n  summary: " << directory.file("summary.json").string() << "\n";
  }
  if (record) *record = {identity, report};
  print_event_summary(std::cerr, report.events);
  if (exit_code != kExitOk) std::cerr << "furrow: run ended: " << report.message << "\n";
  if (!written) return kExitRuntimeFault;
  const int plotted = options.plot
                          ? plot_runs({directory.path().string()}, directory.file("plots"), false)
                          : kExitOk;
  return exit_code != kExitOk ? exit_code : plotted;
}

}  // namespace

int run_command(const RunCommandOptions& options, RunRecord* record) {
  // From the command's start: a signal during set-up (a driver's wait for its vehicle, say)
  // also ends with a safe stop, a summary and exit code 7.
  const StopSignals signals;
  const std::atomic<bool>& stop_requested = signals.requested();
  AssemblyResult assembly = assemble_run(options.config_path, options.overrides);
  if (!assembly.assembled) {
    for (const auto& error : assembly.errors) std::cerr << error << "\n";
    std::cerr << "furrow: " << options.config_path.string() << ": " << assembly.errors.size()
              << (assembly.errors.size() == 1 ? " error" : " errors") << "\n";
    return assembly.exit_code;
  }
  const AssembledRun& run = *assembly.assembled;

  const reference::Reference& reference = *run.trajectory;
  std::optional<RunPlugins> plugins = create_plugins(run);
  if (!plugins) return kExitPluginLoad;
  if (!configure_plugins(*plugins, run, stop_requested)) return kExitPluginSetup;

  ControlLoop loop(run.run, participants_of(*plugins, run, reference));
  const std::uint64_t log_bytes =
      planned_ticks(run.run, reference) * loop.log_columns(true).size() * kLogCellBytes;
  int exit_code = kExitOk;
  const std::optional<RunDirectory> directory = prepare_outputs(options, run, log_bytes, exit_code);
  if (!directory) return exit_code;
  const RunIdentity identity = identity_of(options, run);

  const Status activated = activate_plugins(*plugins, stop_requested);
  HookGuard start_up_stop_guard("hardware (" + run.hardware.type + ")", "write");
  RunReport report;
  if (stop_requested.load()) {
    report = interrupted_before_first_tick(*plugins, start_up_stop_guard);
  } else if (!activated) {
    std::cerr << "furrow: " << activated.message() << "\n";
    directory->discard();
    return kExitPluginSetup;
  } else {
    report = loop.run({directory->file("log.csv"), directory->file("events.csv")}, stop_requested);
  }
  const int code = finish_run(options, *directory, identity, report, record);
  plugins->shutdown();
  return code;
}

}  // namespace furrow::runtime
