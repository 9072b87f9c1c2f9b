#include "run_command.hpp"

#include <fstream>
#include <iostream>

#include "furrow/runtime/cli.hpp"
#include "furrow/runtime/control_loop.hpp"
#include "furrow/runtime/managed_plugin.hpp"
#include "furrow/runtime/reference_factory.hpp"
#include "furrow/runtime/run_assembly.hpp"
#include "furrow/runtime/run_summary.hpp"
#include "stop_signals.hpp"

namespace furrow::runtime {

namespace {

template <class Interface>
LoadResult<ManagedPlugin<Interface>> instantiate(const PluginSlot& slot) {
  auto created = create_instance<Interface>(slot.library);
  if (!created) return created.error();
  return ManagedPlugin<Interface>(std::move(created.value()), slot.instance_name, slot.type);
}

}  // namespace

int run_command(const RunCommandOptions& options, RunRecord* record) {
  AssemblyResult assembly = assemble_run(options.config_path, options.overrides);
  if (!assembly.assembled) {
    for (const auto& error : assembly.errors) std::cerr << error << "\n";
    std::cerr << "furrow: " << options.config_path.string() << ": " << assembly.errors.size()
              << (assembly.errors.size() == 1 ? " error" : " errors") << "\n";
    return assembly.exit_code;
  }
  AssembledRun& run = *assembly.assembled;

  std::string reference_error;
  std::unique_ptr<reference::Reference> reference =
      make_reference(run.reference, run.vehicle, reference_error);
  if (!reference) {
    std::cerr << "furrow: reference: " << reference_error << "\n";
    return kExitConfig;
  }

  auto hardware = instantiate<Hardware>(run.hardware);
  auto estimator = instantiate<Estimator>(run.estimator);
  auto controller = instantiate<Controller>(run.controller);
  for (const LoadError* error :
       {hardware ? nullptr : &hardware.error(), estimator ? nullptr : &estimator.error(),
        controller ? nullptr : &controller.error()}) {
    if (error) {
      std::cerr << "furrow: " << error->message << "\n";
      return kExitPluginLoad;
    }
  }

  PluginContext context;
  context.vehicle = run.vehicle;
  context.period_s = run.run.period_s;
  context.seed = run.run.seed;
  context.reference = reference.get();
  context.config_directory = run.config_directory;

  auto setup = [&](auto& managed, const PluginSlot& slot) -> bool {
    PluginContext own = context;
    own.instance_name = slot.instance_name;
    Status status = managed.configure(slot.parameters, own);
    if (status) status = managed.activate();
    if (!status) std::cerr << "furrow: " << status.message() << "\n";
    return static_cast<bool>(status);
  };
  if (!setup(hardware.value(), run.hardware) || !setup(estimator.value(), run.estimator) ||
      !setup(controller.value(), run.controller)) {
    return kExitPluginSetup;
  }

  const std::filesystem::path output_directory =
      options.output_directory.empty() ? std::filesystem::path("runs") / options.config_path.stem()
                                       : options.output_directory;
  std::error_code error;
  std::filesystem::create_directories(output_directory, error);
  if (error) {
    std::cerr << "furrow: " << output_directory.string()
              << ": cannot create output directory: " << error.message() << "\n";
    return kExitUsage;
  }
  {
    std::ofstream config_copy(output_directory / "config.toml", std::ios::trunc);
    config_copy << "# Merged configuration of this run (scenario, file and --set overrides).\n"
                << run.document->to_toml();
  }

  LoopParticipants participants;
  participants.hardware = &hardware.value().get();
  participants.estimator = &estimator.value().get();
  participants.controller = &controller.value().get();
  participants.reference = reference.get();
  participants.hardware_name = run.hardware.type;
  participants.hardware_diagnostics = hardware.value().get().diagnostic_names();
  participants.estimator_diagnostics = estimator.value().get().diagnostic_names();
  participants.controller_diagnostics = controller.value().get().diagnostic_names();

  RunReport report;
  {
    StopSignals signals;
    ControlLoop loop(run.run, std::move(participants));
    report = loop.run(output_directory / "log.csv", signals.requested());
  }

  const int exit_code = report.outcome == RunOutcome::completed        ? kExitOk
                        : report.outcome == RunOutcome::interrupted    ? kExitInterrupted
                        : report.outcome == RunOutcome::sensor_timeout ? kExitSensorTimeout
                                                                       : kExitRuntimeFault;
  RunIdentity identity;
  identity.config_path = options.config_path.string();
  identity.estimator_type = run.estimator.type;
  identity.controller_type = run.controller.type;
  identity.hardware_type = run.hardware.type;
  identity.period_s = run.run.period_s;
  identity.mode = run.run.mode == ClockMode::realtime ? "realtime" : "fast";
  identity.seed = run.run.seed;

  const Status written =
      write_summary_json(output_directory / "summary.json", identity, report, exit_code);
  if (!written) std::cerr << "furrow: " << written.message() << "\n";
  if (!options.quiet) {
    print_result_table(std::cout, identity, report);
    std::cout << "\n  log: " << (output_directory / "log.csv").string()
              << "\n  summary: " << (output_directory / "summary.json").string() << "\n";
  }
  if (record) *record = {identity, report};
  if (exit_code != kExitOk) std::cerr << "furrow: run ended: " << report.message << "\n";

  controller.value().shutdown();
  estimator.value().shutdown();
  hardware.value().shutdown();
  return written ? exit_code : kExitRuntimeFault;
}

}  // namespace furrow::runtime
