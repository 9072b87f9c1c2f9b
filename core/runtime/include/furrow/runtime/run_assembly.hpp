#pragma once
// Turns a config file into everything a run needs, validating all of it first: the core's
// tables, the reference (built, so a bad CSV or an unreachable curve is found here), each
// slot's plugin (found, opened, right kind), its parameters against the plugin's own schema
// and then its validate hook. All problems of a file are collected before any plugin is
// created; `furrow check` and `furrow run` both start here, so they refuse the same configs.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "furrow/runtime/config.hpp"
#include "furrow/runtime/plugin_loader.hpp"
#include "furrow/runtime/run_settings.hpp"

namespace furrow::runtime {

struct PluginSlot {
  std::string instance_name;  ///< "estimator", "controller", "hardware", "controller.fallback".
  PluginKind kind = PluginKind::estimator;
  std::string type;  ///< As written in the config.
  std::shared_ptr<const PluginLibrary> library;
  ParameterSet parameters;
};

struct AssembledRun {
  std::shared_ptr<const ConfigDocument> document;
  RunSettings run;
  model::VehicleConstants vehicle;
  ReferenceSettings reference;
  /// Built from `reference`; the plugins' context points at it.
  std::unique_ptr<const reference::Reference> trajectory;
  std::filesystem::path config_directory;
  PluginSlot estimator, controller, hardware;
  /// `[controller] fallback = {...}`, its own `fallback`, ...: instance names
  /// "controller.fallback", "controller.fallback.fallback", ..., in chain order.
  std::vector<PluginSlot> controller_fallbacks;
};

struct AssemblyResult {
  std::unique_ptr<AssembledRun> assembled;  ///< Null when anything failed.
  std::vector<std::string> errors;          ///< One line each, ready to print.
  int exit_code = 0;                        ///< kExitConfig or kExitPluginLoad when failed.
};

/// The context a slot's plugin gets in validate and configure (stop_requested left null).
PluginContext plugin_context(const AssembledRun& run, const PluginSlot& slot);

AssemblyResult assemble_run(const std::filesystem::path& config_path,
                            const std::vector<std::string>& overrides);

}  // namespace furrow::runtime
