#include "furrow/runtime/run_assembly.hpp"

#include <array>
#include <fstream>
#include <span>

#include "furrow/runtime/cli.hpp"
#include "reference_assembly.hpp"

namespace furrow::runtime {

namespace {

constexpr std::array<std::string_view, 7> kTopLevelTables = {
    "run", "vehicle", "reference", "estimator", "controller", "hardware", "plugins"};
constexpr std::array<std::string_view, 1> kSlotReservedKeys = {"type"};
/// A controller's table may also name its fallback controller.
constexpr std::array<std::string_view, 2> kControllerReservedKeys = {"type", "fallback"};

/// Runs the plugin's validate hook on its schema-checked table: each issue becomes a config
/// error at its key (an absent key, or the table as a whole, at the slot's table).
void validate_slot(const ConfigDocument& document, const AssembledRun& run, const PluginSlot& slot,
                   std::vector<ConfigError>& config_errors) {
  ValidateFunction* validate = slot.library->descriptor().validate;
  if (validate == nullptr) return;
  std::vector<ParameterIssue> issues;
  try {
    issues = validate(slot.parameters, plugin_context(run, slot));
  } catch (const std::exception& failure) {
    issues.push_back({"", std::string("the plugin's validate hook threw: ") + failure.what()});
  } catch (...) {
    issues.push_back({"", "the plugin's validate hook threw an unknown exception"});
  }
  for (const ParameterIssue& issue : issues) {
    const std::string key =
        issue.key.empty() ? slot.instance_name : slot.instance_name + "." + issue.key;
    const SourceLocation where = document.contains(key) ? document.location_of(key)
                                                        : document.location_of(slot.instance_name);
    config_errors.push_back({where, key, issue.message});
  }
}

/// A plugin's string parameter whose key ends in `_path` names an input file: it is resolved
/// against the directory of the file that sets it (the working directory for --set) and must
/// be a readable regular file, so `check` refuses what `run` would fail on at configure.
void resolve_path_parameters(const ConfigDocument& document, PluginSlot& slot,
                             std::vector<ConfigError>& config_errors) {
  const ParameterSchema& schema = slot.library->schema();
  for (const ParameterSpec& spec : schema.specs()) {
    const std::string& key = spec.key;
    if (spec.type != ParameterType::string || key.size() < 5 ||
        key.compare(key.size() - 5, 5, "_path") != 0 || !slot.parameters.contains(key)) {
      continue;
    }
    const std::string dotted = slot.instance_name + "." + key;
    const std::filesystem::path written = slot.parameters.string(key);
    if (written.empty() || !document.contains(dotted)) continue;
    const std::filesystem::path resolved =
        (written.is_absolute() ? written : document.directory_of(dotted) / written)
            .lexically_normal();
    std::error_code error;
    const bool regular = std::filesystem::is_regular_file(resolved, error);
    if (!regular || !std::ifstream(resolved)) {
      config_errors.push_back(
          {document.location_of(dotted), dotted,
           "file '" + resolved.string() + (regular ? "' is not readable" : "' does not exist") +
               " (relative paths are taken from the directory of the file that sets them)"});
      continue;
    }
    slot.parameters.set(key, std::filesystem::absolute(resolved, error).string());
  }
}

/// Locates a slot's plugin and validates the slot's table against its schema; true when the
/// table passed it. A slot whose plugin cannot be loaded still gets its load error reported
/// with the config's location.
bool assemble_slot(const ConfigDocument& document, const PluginLoader& loader, PluginSlot& slot,
                   std::vector<ConfigError>& config_errors, std::vector<std::string>& load_errors) {
  const std::string type_key = slot.instance_name + ".type";
  const std::optional<std::string> type = document.string_at(type_key);
  if (!type || type->empty()) {
    const SourceLocation where = document.location_of(slot.instance_name);
    const bool present = document.contains(type_key);
    config_errors.push_back(
        {where, type_key,
         present ? "expected string (the " + std::string(plugin_kind_name(slot.kind)) +
                       " plugin's type name)"
                 : "missing required key (string): the " +
                       std::string(plugin_kind_name(slot.kind)) + " plugin's type name"});
    return false;
  }
  slot.type = *type;
  // A library path in `type` is relative to the file that sets it, as every path is.
  auto opened = loader.open(slot.type, slot.kind, document.directory_of(type_key));
  if (!opened) {
    const SourceLocation where = document.location_of(type_key);
    ConfigError error{where, type_key, opened.error().message};
    load_errors.push_back(error.to_string());
    return false;
  }
  slot.library = opened.value();
  const std::size_t errors_before = config_errors.size();
  const std::span<const std::string_view> reserved =
      slot.kind == PluginKind::controller
          ? std::span<const std::string_view>(kControllerReservedKeys)
          : std::span<const std::string_view>(kSlotReservedKeys);
  slot.parameters =
      document.validate(slot.instance_name, slot.library->schema(), config_errors, reserved);
  resolve_path_parameters(document, slot, config_errors);
  return config_errors.size() == errors_before;
}

/// The controller's fallback chain: each `fallback` table a controller slot of its own, found,
/// opened and validated like the primary, its keys reported as `controller.fallback.<key>`.
/// `passed[i]`: whether fallback i's table passed its schema (so its validate hook may run).
std::vector<PluginSlot> assemble_fallbacks(const ConfigDocument& document,
                                           const PluginLoader& loader,
                                           std::vector<ConfigError>& config_errors,
                                           std::vector<std::string>& load_errors,
                                           std::vector<bool>& passed) {
  std::vector<PluginSlot> fallbacks;
  for (std::string instance = "controller.fallback"; document.contains(instance);
       instance += ".fallback") {
    if (!document.is_table(instance)) {
      config_errors.push_back(
          {document.location_of(instance), instance,
           "expected table: the fallback controller's type and its parameters, e.g. "
           "fallback = { type = \"lmpc\" }"});
      break;
    }
    PluginSlot& slot = fallbacks.emplace_back();
    slot.instance_name = instance;
    slot.kind = PluginKind::controller;
    passed.push_back(assemble_slot(document, loader, slot, config_errors, load_errors));
  }
  return fallbacks;
}

}  // namespace

PluginContext plugin_context(const AssembledRun& run, const PluginSlot& slot) {
  PluginContext context;
  context.instance_name = slot.instance_name;
  context.vehicle = run.vehicle;
  context.period_s = run.run.period_s;
  context.seed = run.run.seed;
  context.reference = run.trajectory.get();
  context.config_directory = run.config_directory;
  return context;
}

AssemblyResult assemble_run(const std::filesystem::path& config_path,
                            const std::vector<std::string>& overrides) {
  AssemblyResult result;
  ConfigLoadResult loaded = ConfigDocument::load(config_path, overrides);
  if (!loaded.document) {
    for (const auto& error : loaded.errors) result.errors.push_back(error.to_string());
    result.exit_code = kExitConfig;
    return result;
  }
  const ConfigDocument& document = *loaded.document;
  auto assembled = std::make_unique<AssembledRun>();
  assembled->document = loaded.document;
  assembled->config_directory = std::filesystem::absolute(config_path).parent_path();

  std::vector<ConfigError> config_errors;
  std::vector<std::string> load_errors;
  document.check_top_level(kTopLevelTables, config_errors);

  const ParameterSet run_values = document.validate("run", run_schema(), config_errors);
  const ParameterSet vehicle_values = document.validate("vehicle", vehicle_schema(), config_errors);
  const ParameterSet reference_values =
      document.validate("reference", reference_schema(), config_errors);
  const ParameterSet plugin_values = document.validate("plugins", plugins_schema(), config_errors);

  const std::size_t core_errors = config_errors.size();
  if (core_errors == 0) {
    assembled->run = run_settings_from(run_values);
    assembled->vehicle = vehicle_constants_from(vehicle_values);
    steering_limits_from(vehicle_values, assembled->run.envelope);
    assembled->run.command_bounds = command_bounds_from(vehicle_values);
    assembled->reference =
        reference_settings_from(reference_values, document.directory_of("reference.path"));
    if (assembled->reference.type == "csv" && assembled->reference.csv_path.empty()) {
      config_errors.push_back({document.location_of("reference.type"), "reference.path",
                               "missing required key (string): a CSV reference needs a path"});
    } else {
      assembled->trajectory = assemble_reference(document, assembled->reference, assembled->vehicle,
                                                 assembled->run.envelope, config_errors);
    }
  }
  // The plugins' validate hooks see what configure() will see, so only with sound core tables.
  const bool core_sound = config_errors.empty();
  const auto config_paths =
      core_errors == 0
          ? plugin_paths_from(plugin_values, document.directory_of("plugins.search_paths"))
          : std::vector<std::filesystem::path>{};
  const PluginLoader loader = PluginLoader::standard(config_paths);

  assembled->hardware = {"hardware", PluginKind::hardware, {}, {}, {}};
  assembled->estimator = {"estimator", PluginKind::estimator, {}, {}, {}};
  assembled->controller = {"controller", PluginKind::controller, {}, {}, {}};
  std::vector<PluginSlot*> valid_slots;
  for (PluginSlot* slot : {&assembled->hardware, &assembled->estimator, &assembled->controller}) {
    if (assemble_slot(document, loader, *slot, config_errors, load_errors)) {
      valid_slots.push_back(slot);
    }
  }
  std::vector<bool> fallback_passed;
  assembled->controller_fallbacks =
      assemble_fallbacks(document, loader, config_errors, load_errors, fallback_passed);
  for (std::size_t i = 0; i < assembled->controller_fallbacks.size(); ++i) {
    if (fallback_passed[i]) valid_slots.push_back(&assembled->controller_fallbacks[i]);
  }
  if (core_sound) {
    for (const PluginSlot* slot : valid_slots) {
      validate_slot(document, *assembled, *slot, config_errors);
    }
  }

  for (const auto& error : config_errors) result.errors.push_back(error.to_string());
  for (const auto& error : load_errors) result.errors.push_back(error);
  if (!config_errors.empty()) {
    result.exit_code = kExitConfig;
  } else if (!load_errors.empty()) {
    result.exit_code = kExitPluginLoad;
  } else {
    result.assembled = std::move(assembled);
  }
  return result;
}

}  // namespace furrow::runtime
