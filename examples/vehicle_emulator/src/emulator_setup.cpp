#include "emulator_setup.hpp"

#include <string_view>

#include "furrow/runtime/config.hpp"
#include "furrow/runtime/parameter_checks.hpp"
#include "furrow/runtime/reference_factory.hpp"
#include "furrow/runtime/run_settings.hpp"
#include "furrow/runtime/secret_file.hpp"
#include "furrow/sim/sim_config.hpp"

namespace furrow::emulator {

using runtime::ParameterSchema;
using runtime::ParameterSet;

ParameterSchema emulator_schema() {
  ParameterSchema schema;
  schema.add(runtime::string_spec(
      "bind", "0.0.0.0:47000",
      "Local address:port; sensor packets leave from it, commands arrive on it"));
  schema.add(runtime::string_spec(
      "peer", "127.0.0.1:47001", "The core's address:port; commands from anyone else are dropped"));
  schema.add(
      runtime::real_spec("sensor_rate_hz", 5.0, {0.1, 1000.0}, "Hz", "Sensor packets per second"));
  schema.add(runtime::real_spec("physics_rate_hz", 50.0, {1.0, 10000.0}, "Hz",
                                "Plant updates (and command polls) per second"));
  schema.add(runtime::real_spec("command_timeout_s", 1.0, {0.01, 600.0}, "s",
                                "No valid command for this long: hydrostat to 0, steering held"));
  // The choice is made with the command line's --key / --insecure, so no table check here.
  udp::add_link_security_parameters(schema);
  return schema;
}

namespace {

/// --key (relative to the working directory) or [emulator].key_file (relative to the config).
void read_security(const CommandLine& command_line, const ParameterSet& emulator,
                   const std::filesystem::path& config_directory, EmulatorSettings& settings,
                   std::vector<std::string>& errors) {
  const bool from_command_line = !command_line.key_file.empty() || command_line.insecure;
  std::filesystem::path key_file = command_line.key_file;
  bool insecure = command_line.insecure;
  if (!from_command_line) {
    const std::string& table_key = emulator.string("key_file");
    if (!table_key.empty()) key_file = runtime::resolve_against(table_key, config_directory);
    insecure = emulator.boolean("insecure");
  }
  const runtime::Status status = udp::read_link_security(key_file, insecure, "", settings.security);
  if (status) return;
  if (!from_command_line && key_file.empty() && !insecure) {
    errors.push_back(
        "--key: missing: the link key file the core's hardware.key_file names (wire protocol "
        "v2; or [emulator].key_file), or --insecure for the unauthenticated v1");
    return;
  }
  // "key_file: ..." or "insecure: ...", named as the user wrote it.
  const std::string& message = status.message();
  const std::size_t colon = message.find(": ");
  const std::string key = message.substr(0, colon);
  const std::string name =
      from_command_line ? (key == "key_file" ? "--key" : "--insecure") : "emulator." + key;
  errors.push_back(name + message.substr(colon));
}

}  // namespace

SetupResult load_setup(const CommandLine& command_line) {
  SetupResult result;
  auto setup = std::make_unique<EmulatorSetup>();
  ParameterSet run = runtime::defaults(runtime::run_schema());
  ParameterSet vehicle = runtime::defaults(runtime::vehicle_schema());
  ParameterSet reference = runtime::defaults(runtime::reference_schema());
  ParameterSet emulator = runtime::defaults(emulator_schema());
  ParameterSet sim;  // The sim fills absent keys with its defaults.

  if (!command_line.config.empty()) {
    const runtime::ConfigLoadResult loaded = runtime::ConfigDocument::load(command_line.config);
    for (const auto& error : loaded.errors) result.errors.push_back(error.to_string());
    if (!loaded.document) return result;
    const runtime::ConfigDocument& document = *loaded.document;
    std::vector<runtime::ConfigError> errors;
    run = document.validate("run", runtime::run_schema(), errors);
    vehicle = document.validate("vehicle", runtime::vehicle_schema(), errors);
    reference = document.validate("reference", runtime::reference_schema(), errors);
    emulator = document.validate("emulator", emulator_schema(), errors);
    const auto type = document.string_at("hardware.type");
    if (type && *type != "sim") {
      // Another driver's table: its keys are not the sim's, so only the type is reported.
      runtime::ConfigError error;
      error.where = document.location_of("hardware.type");
      error.key_path = "hardware.type";
      error.message =
          "the emulator runs the simulated vehicle and reads its parameters here: "
          "expected \"sim\", got \"" +
          *type + "\" (try configs/scenarios/figure8_wet.toml)";
      errors.push_back(error);
    } else {
      const std::string_view reserved[] = {"type"};
      sim = document.validate("hardware", sim::sim_parameter_schema(), errors, reserved);
    }
    for (const auto& error : errors) result.errors.push_back(error.to_string());
    setup->config_directory = document.directory_of("reference");
  }

  EmulatorSettings& settings = setup->settings;
  auto endpoint = [&](const char* key, udp::Ipv4Endpoint& out) {
    const std::string& text = emulator.string(key);
    if (const auto parsed = parse_endpoint(text)) {
      out = *parsed;
    } else {
      result.errors.push_back(std::string("emulator.") + key + ": '" + text +
                              "' is not an IPv4 address and port (a.b.c.d:port)");
    }
  };
  endpoint("bind", settings.bind);
  endpoint("peer", settings.peer);
  settings.sensor_rate_hz = emulator.real("sensor_rate_hz");
  settings.physics_rate_hz = emulator.real("physics_rate_hz");
  settings.command_timeout_s = emulator.real("command_timeout_s");
  if (command_line.bind) settings.bind = *command_line.bind;
  if (command_line.peer) settings.peer = *command_line.peer;
  if (command_line.sensor_rate_hz) settings.sensor_rate_hz = *command_line.sensor_rate_hz;
  if (command_line.physics_rate_hz) settings.physics_rate_hz = *command_line.physics_rate_hz;
  if (command_line.command_timeout_s) settings.command_timeout_s = *command_line.command_timeout_s;
  settings.duration_s = command_line.duration_s.value_or(0.0);
  settings.truth_log = command_line.truth_log;
  read_security(command_line, emulator,
                command_line.config.empty()
                    ? std::filesystem::path()
                    : std::filesystem::absolute(command_line.config).parent_path(),
                settings, result.errors);
  if (settings.physics_rate_hz < settings.sensor_rate_hz) {
    result.errors.push_back("the physics rate (" + runtime::to_toml_text(settings.physics_rate_hz) +
                            " Hz) must be at least the sensor rate (" +
                            runtime::to_toml_text(settings.sensor_rate_hz) + " Hz)");
  }
  if (!result.errors.empty()) return result;

  setup->vehicle = runtime::vehicle_constants_from(vehicle);
  setup->seed = command_line.seed.value_or(runtime::run_settings_from(run).seed);
  if (command_line.seed) sim.set("seed", static_cast<std::int64_t>(*command_line.seed));
  setup->sim_parameters = std::move(sim);
  std::string error;
  setup->reference = runtime::make_reference(
      runtime::reference_settings_from(reference, setup->config_directory), setup->vehicle, error);
  if (!setup->reference) {
    result.errors.push_back("reference: " + error);
    return result;
  }
  result.setup = std::move(setup);
  return result;
}

}  // namespace furrow::emulator
