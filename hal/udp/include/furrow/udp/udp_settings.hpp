#pragma once
// The "udp" plugin's parameters: the schema it declares and the typed settings read from a
// validated ParameterSet (absent keys take the schema's defaults). Addresses are checked here,
// since the schema only knows they are strings.

#include <filesystem>
#include <string>
#include <vector>

#include "furrow/runtime/parameters.hpp"
#include "furrow/runtime/plugin.hpp"
#include "furrow/runtime/status.hpp"
#include "furrow/udp/link_security.hpp"
#include "furrow/udp/udp_socket.hpp"
#include "furrow/udp/wire_protocol.hpp"

namespace furrow::udp {

struct UdpSettings {
  Ipv4Endpoint bind{0, 47001};
  Ipv4Endpoint peer{0x7F000001, 47000};
  double startup_timeout_s = 5.0;
  double stale_after_s = 0.5;
  FixQuality minimum_fix = FixQuality::fixed_rtk;
  LinkSecurity security;  ///< The key (v2), or none with insecure = true (v1).
};

runtime::ParameterSchema udp_parameter_schema();

/// Fills `settings` and loads the key file (relative to `config_directory`); returns every
/// problem at once, each naming its key (addresses, ports, timeouts, the key file).
std::vector<runtime::ParameterIssue> udp_settings_issues(
    const runtime::ParameterSet& parameters, const std::filesystem::path& config_directory,
    UdpSettings& settings);

/// udp_settings_issues as one error: "<instance>.<key>: message", one a line.
runtime::Status read_udp_settings(const runtime::ParameterSet& parameters,
                                  const std::string& instance_name,
                                  const std::filesystem::path& config_directory,
                                  UdpSettings& settings);

}  // namespace furrow::udp
