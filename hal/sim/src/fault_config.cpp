#include "fault_config.hpp"

#include <array>
#include <memory>
#include <string>
#include <string_view>
#include <tuple>
#include <utility>

#include "furrow/model/vehicle_layout.hpp"

namespace furrow::sim {

using runtime::ParameterSchema;
using runtime::ParameterSet;
using runtime::ParameterType;
using runtime::ParameterValue;

namespace {

constexpr std::uint32_t kAllChannels = (1u << model::kOutputSize) - 1u;
constexpr std::uint32_t kGnssChannels = (1u << model::output::xt) | (1u << model::output::yt) |
                                        (1u << model::output::xi) | (1u << model::output::yi);

std::vector<std::string> channel_choices() {
  std::vector<std::string> choices(std::begin(model::kOutputNames), std::end(model::kOutputNames));
  choices.emplace_back("gnss");
  choices.emplace_back("all");
  return choices;
}

std::uint32_t channel_mask(std::string_view channel) {
  if (channel == "gnss") return kGnssChannels;
  if (channel == "all") return kAllChannels;
  for (int j = 0; j < model::kOutputSize; ++j) {
    if (channel == model::kOutputNames[j]) return 1u << j;
  }
  return 0;  // Unreachable after the schema's choice check.
}

void add_call_spec(ParameterSchema& schema) {
  schema.add({.key = "call",
              .type = ParameterType::string,
              .choices = {"read", "write"},
              .unit = "",
              .doc = "The driver call the fault hits."});
}

std::shared_ptr<const ParameterSchema> sensor_schema() {
  auto schema = std::make_shared<ParameterSchema>();
  add_window_specs(*schema);
  schema->add({.key = "channel",
               .type = ParameterType::string,
               .choices = channel_choices(),
               .unit = "",
               .doc = "A measured output, gnss (its four positions) or all nine."});
  schema->add({.key = "mode",
               .type = ParameterType::string,
               .choices = {"nan", "inf", "frozen"},
               .unit = "",
               .doc = "The channel reads NaN, +Inf or its last value, flagged valid."});
  return schema;
}

std::shared_ptr<const ParameterSchema> failure_schema() {
  auto schema = std::make_shared<ParameterSchema>();
  add_window_specs(*schema);
  add_call_spec(*schema);
  return schema;
}

std::shared_ptr<const ParameterSchema> latency_schema() {
  auto schema = std::make_shared<ParameterSchema>();
  add_window_specs(*schema);
  add_call_spec(*schema);
  schema->add({.key = "latency_s",
               .type = ParameterType::real,
               .minimum = 0.0,
               .maximum = 10.0,
               .unit = "s",
               .doc = "Wall-clock time the call takes on top of its own."});
  return schema;
}

std::shared_ptr<const ParameterSchema> actuator_schema() {
  auto schema = std::make_shared<ParameterSchema>();
  add_window_specs(*schema);
  schema->add({.key = "actuator",
               .type = ParameterType::string,
               .choices = {"tractor_steering", "trailer_steering", "hydrostat"},
               .unit = "",
               .doc = "The actuator that fails."});
  schema->add({.key = "mode",
               .type = ParameterType::string,
               .choices = {"stuck", "saturated_max", "saturated_min"},
               .unit = "",
               .doc = "Held where it was, or run to one end of its range."});
  return schema;
}

std::shared_ptr<const ParameterSchema> traction_loss_schema() {
  const TractionLoss defaults{};
  auto schema = std::make_shared<ParameterSchema>();
  add_window_specs(*schema);
  for (const auto& [key, value, doc] :
       {std::tuple{"mu", defaults.ceiling.mu, "Ceiling of the longitudinal traction."},
        std::tuple{"kappa", defaults.ceiling.kappa, "Ceiling of the tractor side-slip traction."},
        std::tuple{"eta", defaults.ceiling.eta, "Ceiling of the trailer side-slip traction."}}) {
    schema->add({.key = key,
                 .type = ParameterType::real,
                 .default_value = ParameterValue{value},
                 .minimum = 0.0,
                 .maximum = 1.0,
                 .unit = "",
                 .doc = doc});
  }
  return schema;
}

void add_fault_array(ParameterSchema& schema, const char* key, const char* doc,
                     std::shared_ptr<const ParameterSchema> element) {
  schema.add({.key = key,
              .type = ParameterType::table_array,
              .default_value = ParameterValue{std::vector<ParameterSet>{}},
              .unit = "",
              .doc = doc,
              .element_schema = std::move(element)});
}

TimeWindow read_window(detail::SettingsReader& element) {
  return {element.real("start_s"), element.real("duration_s")};
}

IoCall read_call(detail::SettingsReader& element) {
  return element.string("call") == "write" ? IoCall::write : IoCall::read;
}

template <class Fault, class ReadOne>
void read_faults(detail::SettingsReader& reader, const std::string& key, std::vector<Fault>& out,
                 ReadOne read_one) {
  out.clear();
  const std::vector<ParameterSet>& tables = reader.tables(key);
  out.reserve(tables.size());
  for (std::size_t k = 0; k < tables.size(); ++k) {
    detail::SettingsReader element = reader.element(key, tables[k], k);
    out.push_back(read_one(element));
  }
}

}  // namespace

void add_window_specs(ParameterSchema& schema) {
  schema.add({.key = "start_s",
              .type = ParameterType::real,
              .minimum = 0.0,
              .unit = "s",
              .doc = "Start of the window (inclusive)."});
  schema.add({.key = "duration_s",
              .type = ParameterType::real,
              .minimum = 0.0,
              .unit = "s",
              .doc = "Length of the window; it ends (exclusive) at start_s + duration_s."});
}

void add_fault_specs(ParameterSchema& schema) {
  add_fault_array(schema, "faults.sensors",
                  "Corrupted channels {start_s, duration_s, channel, mode}.", sensor_schema());
  add_fault_array(schema, "faults.io_failures", "Failing driver calls {start_s, duration_s, call}.",
                  failure_schema());
  add_fault_array(schema, "faults.io_latency",
                  "Slow driver calls {start_s, duration_s, call, latency_s}.", latency_schema());
  add_fault_array(schema, "faults.actuators",
                  "Stuck or saturated actuators {start_s, duration_s, actuator, mode}.",
                  actuator_schema());
  add_fault_array(schema, "faults.traction_losses",
                  "Traction ceilings {start_s, duration_s, mu, kappa, eta}.",
                  traction_loss_schema());
}

void read_fault_settings(detail::SettingsReader& reader, FaultSettings& faults) {
  read_faults(reader, "faults.sensors", faults.sensors, [](detail::SettingsReader& element) {
    const std::string mode = element.string("mode");
    return SensorFault{read_window(element), channel_mask(element.string("channel")),
                       mode == "inf"      ? SensorFaultMode::inf
                       : mode == "frozen" ? SensorFaultMode::frozen
                                          : SensorFaultMode::nan};
  });
  read_faults(reader, "faults.io_failures", faults.failures, [](detail::SettingsReader& element) {
    return IoFailure{read_window(element), read_call(element)};
  });
  read_faults(reader, "faults.io_latency", faults.latencies, [](detail::SettingsReader& element) {
    return IoLatency{read_window(element), read_call(element), element.real("latency_s")};
  });
  read_faults(reader, "faults.actuators", faults.actuators, [](detail::SettingsReader& element) {
    const std::string actuator = element.string("actuator");
    const std::string mode = element.string("mode");
    return ActuatorFault{read_window(element),
                         actuator == "hydrostat"          ? ActuatorId::hydrostat
                         : actuator == "trailer_steering" ? ActuatorId::trailer_steering
                                                          : ActuatorId::tractor_steering,
                         mode == "saturated_max"   ? ActuatorFaultMode::saturated_max
                         : mode == "saturated_min" ? ActuatorFaultMode::saturated_min
                                                   : ActuatorFaultMode::stuck};
  });
  read_faults(reader, "faults.traction_losses", faults.traction_losses,
              [](detail::SettingsReader& element) {
                return TractionLoss{
                    read_window(element),
                    {element.real("mu"), element.real("kappa"), element.real("eta")}};
              });
}

}  // namespace furrow::sim
