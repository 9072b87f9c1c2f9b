#pragma once
// The emulator's command line: what it binds, whom it talks to, which scenario it drives.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "furrow/udp/udp_socket.hpp"

namespace furrow::emulator {

/// Values given on the command line; absent ones come from the config's [emulator] table or
/// the defaults (emulator_settings.hpp).
struct CommandLine {
  bool help = false;
  std::optional<udp::Ipv4Endpoint> bind;
  std::optional<udp::Ipv4Endpoint> peer;
  std::filesystem::path config;
  std::optional<double> duration_s;
  std::optional<std::uint64_t> seed;
  std::optional<double> sensor_rate_hz;
  std::optional<double> physics_rate_hz;
  std::optional<double> command_timeout_s;
  std::filesystem::path truth_log;
  std::filesystem::path key_file;      ///< --key: the link key (relative to the working dir).
  bool insecure = false;               ///< --insecure: wire protocol v1, no authentication.
  std::filesystem::path generate_key;  ///< --generate-key: write a new key there and exit.
};

struct CommandLineResult {
  CommandLine options;
  std::string error;  ///< Empty when the command line is valid.
};

CommandLineResult parse_command_line(const std::vector<std::string>& arguments);

/// "a.b.c.d:port" with a port in [1, 65535].
std::optional<udp::Ipv4Endpoint> parse_endpoint(const std::string& text);

std::string usage_text();

}  // namespace furrow::emulator
