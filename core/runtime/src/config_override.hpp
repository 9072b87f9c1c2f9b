#pragma once
// `--set dotted.key=value` overrides: parsing one into a key path and a located value, and
// applying it to the merged tree.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "config_node.hpp"
#include "furrow/runtime/config.hpp"

namespace furrow::runtime::config_detail {

inline constexpr std::string_view kCommandLine = "<command line>";

struct ParsedOverride {
  std::vector<std::string> key_path;  ///< Bare key components.
  ConfigNode value;                   ///< Located at <command line>:index:column.
};

struct OverrideParseResult {
  std::optional<ParsedOverride> override_value;
  std::optional<ConfigError> error;
};

/// Parses override number `index` (1-based; it becomes the line of every location in it).
/// Columns count bytes of `text` from 1. The value is read as a TOML value; text that is not
/// one is taken as a bare string.
OverrideParseResult parse_override(std::string_view text, int index);

/// Sets the override's value in `root`, creating missing tables. Fails (returns the error)
/// when a key on the way names something that is not a table.
std::optional<ConfigError> apply_override(ConfigNode& root, ParsedOverride&& override_value);

}  // namespace furrow::runtime::config_detail
