#pragma once
// Reads the sim's typed settings from a parameter set that passed its schema
// (runtime::parameter_issues): absent keys take the schema's defaults, so tests may pass a
// partial set. The checks the schema cannot express are collected, named by their key path, so
// configure() reports them all at once.

#include <cstdint>
#include <string>
#include <vector>

#include "furrow/runtime/parameters.hpp"
#include "furrow/runtime/plugin.hpp"

namespace furrow::sim::detail {

class SettingsReader {
 public:
  /// `set` must have passed parameter_issues(schema, set). `context` prefixes every key in
  /// messages ("faults.sensors[0].").
  SettingsReader(const runtime::ParameterSet& set, const runtime::ParameterSchema& schema,
                 std::string context, std::vector<runtime::ParameterIssue>& errors);

  double real(const std::string& key) const { return values_.real(key); }
  std::int64_t integer(const std::string& key) const { return values_.integer(key); }
  const std::string& string(const std::string& key) const { return values_.string(key); }
  const std::vector<runtime::ParameterSet>& tables(const std::string& key) const {
    return values_.tables(key);
  }

  void error(const std::string& key, const std::string& message);

  /// A reader for `element`, entry `index` of the table array `key` (as tables() returned
  /// it), reporting into the same list with the element's key path as context.
  SettingsReader element(const std::string& key, const runtime::ParameterSet& element,
                         std::size_t index) const;

 private:
  runtime::ParameterSet values_;
  const runtime::ParameterSchema& schema_;
  std::string context_;
  std::vector<runtime::ParameterIssue>& errors_;
};

}  // namespace furrow::sim::detail
