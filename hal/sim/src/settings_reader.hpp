#pragma once
// Reads the sim's typed settings from a ParameterSet by its schema: absent keys take the
// schema's defaults (so tests may pass a partial set) and every problem is collected, named
// by its key path, so configure() reports them all at once.

#include <cstdint>
#include <string>
#include <vector>

#include "furrow/runtime/parameters.hpp"
#include "furrow/runtime/plugin.hpp"

namespace furrow::sim::detail {

class SettingsReader {
 public:
  /// `context` prefixes every key in messages ("faults.sensors[0].").
  SettingsReader(const runtime::ParameterSet& set, const runtime::ParameterSchema& schema,
                 std::string context, std::vector<runtime::ParameterIssue>& errors);

  double real(const std::string& key);
  std::int64_t integer(const std::string& key);
  std::string string(const std::string& key);
  const std::vector<runtime::ParameterSet>& tables(const std::string& key);
  const runtime::ParameterSchema& element_schema(const std::string& key) const;

  /// Flags every key of the set that the schema does not declare.
  void reject_unknown();
  void error(const std::string& key, const std::string& message);

  /// A reader for `element`, entry `index` of the table array `key` (as tables() returned
  /// it), reporting into the same list with the element's key path as context.
  SettingsReader element(const std::string& key, const runtime::ParameterSet& element,
                         std::size_t index) const;

 private:
  const runtime::ParameterValue* lookup(const std::string& key, const runtime::ParameterSpec* spec);
  void check_range(const std::string& key, const runtime::ParameterSpec& spec, double number);

  const runtime::ParameterSet& set_;
  const runtime::ParameterSchema& schema_;
  std::string context_;
  std::vector<runtime::ParameterIssue>& errors_;
};

}  // namespace furrow::sim::detail
