#include "furrow/udp/udp_settings.hpp"

#include <cstdint>
#include <vector>

#include "furrow/runtime/parameter_checks.hpp"

namespace furrow::udp {

using runtime::choice_spec;
using runtime::integer_spec;
using runtime::ParameterIssue;
using runtime::ParameterSchema;
using runtime::ParameterSet;
using runtime::real_spec;
using runtime::Status;
using runtime::string_spec;

ParameterSchema udp_parameter_schema() {
  ParameterSchema schema;
  schema.add(string_spec("bind_address", "0.0.0.0",
                         "Local IPv4 address to receive sensor packets on (0.0.0.0: every "
                         "interface)"));
  schema.add(integer_spec("bind_port", 47001, {1.0, 65535.0},
                          "Local UDP port to receive sensor packets on"));
  schema.add(string_spec("peer_address", "127.0.0.1",
                         "The vehicle gateway's IPv4 address; packets from anyone else are "
                         "dropped"));
  schema.add(integer_spec("peer_port", 47000, {1.0, 65535.0},
                          "The gateway's UDP port: commands go there, sensor packets must come "
                          "from it"));
  schema.add(real_spec("startup_timeout_s", 5.0, {0.01, 600.0}, "s",
                       "activate() fails when no valid sensor packet arrives within this time"));
  schema.add(real_spec("stale_after_s", 0.5, {0.001, 60.0}, "s",
                       "A packet older than the newest by this much is dropped; read() fails "
                       "when the newest arrived longer ago"));
  schema.add(choice_spec("minimum_fix", "fixed", {"float", "fixed"},
                         "Weakest GNSS fix quality whose antenna position counts as valid"));
  add_link_security_parameters(schema);
  return schema;
}

std::vector<ParameterIssue> udp_settings_issues(const ParameterSet& parameters,
                                                const std::filesystem::path& config_directory,
                                                UdpSettings& settings) {
  const ParameterSchema schema = udp_parameter_schema();
  std::vector<ParameterIssue> issues = runtime::parameter_issues(schema, parameters);
  if (!issues.empty()) return issues;
  // Absent keys take the schema's defaults, so tests may pass only what they change.
  const ParameterSet values = runtime::with_defaults(schema, parameters);
  auto address = [&](const char* key, std::uint32_t& out) {
    const std::string& text = values.string(key);
    if (const auto parsed = parse_ipv4(text)) {
      out = *parsed;
    } else {
      issues.push_back({key, "'" + text + "' is not an IPv4 address"});
    }
  };
  address("bind_address", settings.bind.address);
  settings.bind.port = static_cast<std::uint16_t>(values.integer("bind_port"));
  address("peer_address", settings.peer.address);
  settings.peer.port = static_cast<std::uint16_t>(values.integer("peer_port"));
  settings.startup_timeout_s = values.real("startup_timeout_s");
  settings.stale_after_s = values.real("stale_after_s");
  settings.minimum_fix =
      values.string("minimum_fix") == "float" ? FixQuality::float_rtk : FixQuality::fixed_rtk;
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
