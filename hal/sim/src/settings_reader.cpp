#include "settings_reader.hpp"

#include <utility>

#include "furrow/runtime/parameter_checks.hpp"

namespace furrow::sim::detail {

SettingsReader::SettingsReader(const runtime::ParameterSet& set,
                               const runtime::ParameterSchema& schema, std::string context,
                               std::vector<runtime::ParameterIssue>& errors)
    : values_(runtime::with_defaults(schema, set)),
      schema_(schema),
      context_(std::move(context)),
      errors_(errors) {}

void SettingsReader::error(const std::string& key, const std::string& message) {
  errors_.push_back({context_ + key, message});
}

SettingsReader SettingsReader::element(const std::string& key, const runtime::ParameterSet& element,
                                       std::size_t index) const {
  return SettingsReader(element, *schema_.find(key)->element_schema,
                        context_ + key + "[" + std::to_string(index) + "].", errors_);
}

}  // namespace furrow::sim::detail
