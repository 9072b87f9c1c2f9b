#include "furrow/udp/udp_settings.hpp"

#include <cstdint>
#include <vector>

namespace furrow::udp {

using runtime::ParameterIssue;
using runtime::ParameterSchema;
using runtime::ParameterSet;
using runtime::ParameterType;
using runtime::Status;

ParameterSchema udp_parameter_schema() {
  ParameterSchema schema;
  schema.add({.key = "bind_address",
              .type = ParameterType::string,
              .default_value = std::string("0.0.0.0"),
              .doc = "Local IPv4 address to receive sensor packets on (0.0.0.0: every interface)"});
  schema.add({.key = "bind_port",
              .type = ParameterType::integer,
              .default_value = std::int64_t{47001},
              .minimum = 1,
              .maximum = 65535,
              .doc = "Local UDP port to receive sensor packets on"});
  schema.add({.key = "peer_address",
              .type = ParameterType::string,
              .default_value = std::string("127.0.0.1"),
              .doc = "The vehicle gateway's IPv4 address; packets from anyone else are dropped"});
  schema.add(
      {.key = "peer_port",
       .type = ParameterType::integer,
       .default_value = std::int64_t{47000},
       .minimum = 1,
       .maximum = 65535,
       .doc = "The gateway's UDP port: commands go there, sensor packets must come from it"});
  schema.add({.key = "startup_timeout_s",
              .type = ParameterType::real,
              .default_value = 5.0,
              .minimum = 0.01,
              .maximum = 600.0,
              .unit = "s",
              .doc = "activate() fails when no valid sensor packet arrives within this time"});
  schema.add({.key = "stale_after_s",
              .type = ParameterType::real,
              .default_value = 0.5,
              .minimum = 0.001,
              .maximum = 60.0,
              .unit = "s",
              .doc = "A packet older than the newest by this much is dropped; read() fails when "
                     "the newest arrived longer ago"});
  schema.add({.key = "minimum_fix",
              .type = ParameterType::string,
              .default_value = std::string("fixed"),
              .choices = {"float", "fixed"},
              .doc = "Weakest GNSS fix quality whose antenna position counts as valid"});
  add_link_security_parameters(schema);
  return schema;
}

std::vector<ParameterIssue> udp_settings_issues(const ParameterSet& parameters,
                                                const std::filesystem::path& config_directory,
                                                UdpSettings& settings) {
  // Absent keys take the schema's defaults, so tests may pass only what they change.
  ParameterSet values;
  const ParameterSchema schema = udp_parameter_schema();
  for (const runtime::ParameterSpec& spec : schema.specs()) {
    if (spec.default_value) values.set(spec.key, *spec.default_value);
  }
  for (const auto& [key, value] : parameters.values()) values.set(key, value);

  std::vector<ParameterIssue> issues;
  auto address = [&](const char* key, std::uint32_t& out) {
    const std::string& text = values.string(key);
    if (const auto parsed = parse_ipv4(text)) {
      out = *parsed;
    } else {
      issues.push_back({key, "'" + text + "' is not an IPv4 address"});
    }
  };
  auto port = [&](const char* key, std::uint16_t& out) {
    const std::int64_t value = values.integer(key);
    if (value < 1 || value > 65535) {
      issues.push_back({key, std::to_string(value) + " is not a port in [1, 65535]"});
    } else {
      out = static_cast<std::uint16_t>(value);
    }
  };
  address("bind_address", settings.bind.address);
  port("bind_port", settings.bind.port);
  address("peer_address", settings.peer.address);
  port("peer_port", settings.peer.port);
  settings.startup_timeout_s = values.real("startup_timeout_s");
  settings.stale_after_s = values.real("stale_after_s");
  if (!(settings.startup_timeout_s > 0.0)) issues.push_back({"startup_timeout_s", "must be > 0"});
  if (!(settings.stale_after_s > 0.0)) issues.push_back({"stale_after_s", "must be > 0"});
  const std::string& fix = values.string("minimum_fix");
  if (fix == "float") {
    settings.minimum_fix = FixQuality::float_rtk;
  } else if (fix == "fixed") {
    settings.minimum_fix = FixQuality::fixed_rtk;
  } else {
    issues.push_back({"minimum_fix", "'" + fix + "' is neither \"float\" nor \"fixed\""});
  }
  if (settings.peer.address == 0) {
    issues.push_back({"peer_address", "0.0.0.0 names no sender; give the gateway's address"});
  }
  // The message starts with the key it is about ("key_file: ..." or "insecure: ...").
  const Status security = read_link_security(values, config_directory, "", settings.security);
  if (!security) {
    const std::string& text = security.message();
    const std::size_t colon = text.find(": ");
    issues.push_back({text.substr(0, colon), text.substr(colon + 2)});
  }
  return issues;
}

Status read_udp_settings(const ParameterSet& parameters, const std::string& instance_name,
                         const std::filesystem::path& config_directory, UdpSettings& settings) {
  const std::vector<ParameterIssue> issues =
      udp_settings_issues(parameters, config_directory, settings);
  if (issues.empty()) return Status::ok();
  const std::string prefix =
      (instance_name.empty() ? std::string("hardware") : instance_name) + ".";
  std::string message;
  for (const ParameterIssue& issue : issues) {
    message += (message.empty() ? "" : "\n") + prefix + issue.key + ": " + issue.message;
  }
  return Status::error(message);
}

}  // namespace furrow::udp
