#include "settings_reader.hpp"

#include <cmath>
#include <sstream>
#include <utility>
#include <variant>

namespace furrow::sim::detail {

using runtime::ParameterSchema;
using runtime::ParameterSet;
using runtime::ParameterSpec;
using runtime::ParameterValue;

SettingsReader::SettingsReader(const ParameterSet& set, const ParameterSchema& schema,
                               std::string context, std::vector<runtime::ParameterIssue>& errors)
    : set_(set), schema_(schema), context_(std::move(context)), errors_(errors) {}

double SettingsReader::real(const std::string& key) {
  const ParameterSpec* spec = schema_.find(key);
  const ParameterValue* value = lookup(key, spec);
  if (value == nullptr) return 0.0;
  double number = 0.0;
  if (const auto* d = std::get_if<double>(value)) {
    number = *d;
  } else if (const auto* i = std::get_if<std::int64_t>(value)) {
    number = static_cast<double>(*i);
  } else {
    error(key, "expected a real number");
    return 0.0;
  }
  check_range(key, *spec, number);
  return number;
}

std::int64_t SettingsReader::integer(const std::string& key) {
  const ParameterSpec* spec = schema_.find(key);
  const ParameterValue* value = lookup(key, spec);
  if (value == nullptr) return 0;
  const auto* i = std::get_if<std::int64_t>(value);
  if (i == nullptr) {
    error(key, "expected an integer");
    return 0;
  }
  check_range(key, *spec, static_cast<double>(*i));
  return *i;
}

std::string SettingsReader::string(const std::string& key) {
  const ParameterSpec* spec = schema_.find(key);
  const ParameterValue* value = lookup(key, spec);
  if (value == nullptr) return {};
  const auto* s = std::get_if<std::string>(value);
  if (s == nullptr) {
    error(key, "expected a string");
    return {};
  }
  if (!spec->choices.empty()) {
    bool allowed = false;
    for (const std::string& choice : spec->choices) allowed = allowed || choice == *s;
    if (!allowed) error(key, "\"" + *s + "\" is not one of the allowed values");
  }
  return *s;
}

const std::vector<ParameterSet>& SettingsReader::tables(const std::string& key) {
  static const std::vector<ParameterSet> kNone;
  const ParameterSpec* spec = schema_.find(key);
  const ParameterValue* value = lookup(key, spec);
  if (value == nullptr) return kNone;
  const auto* t = std::get_if<std::vector<ParameterSet>>(value);
  if (t == nullptr) {
    error(key, "expected an array of tables");
    return kNone;
  }
  return *t;
}

const ParameterSchema& SettingsReader::element_schema(const std::string& key) const {
  return *schema_.find(key)->element_schema;
}

void SettingsReader::reject_unknown() {
  for (const auto& [key, value] : set_.values()) {
    (void)value;
    if (schema_.find(key) == nullptr) error(key, "unknown parameter of the sim plugin");
  }
}

void SettingsReader::error(const std::string& key, const std::string& message) {
  errors_.push_back({context_ + key, message});
}

SettingsReader SettingsReader::element(const std::string& key, const ParameterSet& element,
                                       std::size_t index) const {
  return SettingsReader(element, element_schema(key),
                        context_ + key + "[" + std::to_string(index) + "].", errors_);
}

const ParameterValue* SettingsReader::lookup(const std::string& key, const ParameterSpec* spec) {
  if (spec == nullptr) {
    error(key, "not declared in the schema");
    return nullptr;
  }
  const auto it = set_.values().find(key);
  if (it != set_.values().end()) return &it->second;
  if (spec->default_value) return &*spec->default_value;
  error(key, "is required");
  return nullptr;
}

void SettingsReader::check_range(const std::string& key, const ParameterSpec& spec, double number) {
  std::ostringstream message;
  if (!std::isfinite(number)) {
    error(key, "must be finite");
  } else if (spec.minimum && number < *spec.minimum) {
    message << number << " is below the minimum " << *spec.minimum;
    error(key, message.str());
  } else if (spec.maximum && number > *spec.maximum) {
    message << number << " is above the maximum " << *spec.maximum;
    error(key, message.str());
  }
}

}  // namespace furrow::sim::detail
