#pragma once
// A sweep file (docs/sweep.md): strategies (config files), seeds, overrides for every run,
// named scenarios (overrides of their own) and axes (`--set`-style keys with lists of values)
// whose cartesian product makes the cells. Read with the config loader, so every error names
// the file, line, column and key.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "furrow/runtime/config.hpp"

namespace furrow::runtime {

/// One `--set` text ("key=value") and where the sweep file wrote it.
struct SweepOverride {
  std::string text;
  SourceLocation where;
};

/// A key and its values, each already an override; `labels` are the values as TOML text.
struct SweepAxis {
  std::string key;
  std::vector<std::string> labels;
  std::vector<SweepOverride> values;
};

struct SweepScenario {
  std::string name;
  std::vector<SweepOverride> set;
  std::vector<SweepAxis> vary;
};

struct SweepStrategy {
  std::string name;  ///< The config file's stem ("nmhe_nmpc").
  std::filesystem::path config;
  SourceLocation where;
};

struct SweepSpec {
  std::filesystem::path file;
  std::vector<SweepStrategy> strategies;
  std::vector<std::uint64_t> seeds;
  std::vector<SweepOverride> set;        ///< Every run.
  std::vector<SweepScenario> scenarios;  ///< At least one ("default" when none is written).
  std::vector<SweepAxis> vary;           ///< Crossed with every scenario.
};

struct SweepSpecResult {
  std::optional<SweepSpec> spec;  ///< Empty when errors is not.
  std::vector<ConfigError> errors;
};

/// Reads and validates `file` (all errors at once, in document order).
SweepSpecResult load_sweep_spec(const std::filesystem::path& file);

}  // namespace furrow::runtime
