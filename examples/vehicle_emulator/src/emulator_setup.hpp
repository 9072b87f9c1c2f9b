#pragma once
// Everything the emulator needs before it starts, from the command line and the scenario file:
// network endpoints and rates, the vehicle constants, the reference (where the vehicle starts)
// and the sim's parameters. All errors are collected before anything runs.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "emulator_options.hpp"
#include "furrow/model/vehicle_constants.hpp"
#include "furrow/reference/reference.hpp"
#include "furrow/runtime/parameters.hpp"
#include "furrow/udp/link_security.hpp"
#include "furrow/udp/udp_socket.hpp"

namespace furrow::emulator {

struct EmulatorSettings {
  udp::Ipv4Endpoint bind{0, 47000};
  udp::Ipv4Endpoint peer{0x7F000001, 47001};
  double duration_s = 0.0;  ///< 0: until a signal.
  double sensor_rate_hz = 5.0;
  double physics_rate_hz = 50.0;
  double command_timeout_s = 1.0;
  std::filesystem::path truth_log;
  udp::LinkSecurity security;  ///< The key (v2), or none with --insecure (v1).
};

struct EmulatorSetup {
  EmulatorSettings settings;
  model::VehicleConstants vehicle{};
  std::unique_ptr<reference::Reference> reference;
  runtime::ParameterSet sim_parameters;
  std::uint64_t seed = 1;
  std::filesystem::path config_directory;
};

struct SetupResult {
  std::unique_ptr<EmulatorSetup> setup;  ///< Null when `errors` is not empty.
  std::vector<std::string> errors;
};

/// The [emulator] table: bind, peer, sensor_rate_hz, physics_rate_hz, command_timeout_s,
/// key_file, insecure.
runtime::ParameterSchema emulator_schema();

SetupResult load_setup(const CommandLine& command_line);

}  // namespace furrow::emulator
