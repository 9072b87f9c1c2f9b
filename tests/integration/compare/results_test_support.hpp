#pragma once
// Recording a short simulated run and reading its log.csv, for the compare, plot and replay
// tests.

#include <map>
#include <string>
#include <vector>

#include "process.hpp"

namespace furrow::testing {

/// `furrow run configs/<config>.toml` for `duration_s` into `directory`; a test failure when
/// it does not exit 0.
void record_run(const std::string& config, double duration_s, const std::string& directory,
                const std::vector<std::string>& overrides = {});

/// log.csv's fields by column name, as text, one entry per row.
std::map<std::string, std::vector<std::string>> read_log_columns(const std::string& path);

/// Fields as doubles (NaN for an empty field).
std::vector<double> numbers(const std::vector<std::string>& fields);

bool contains(const std::string& text, const std::string& part);

}  // namespace furrow::testing
