#pragma once
// The merged configuration tree. TOML++ drops source positions when nodes are copied, so the
// loader converts each parsed file into this tree, in which every key and value keeps the file,
// line and column that defined it, and table members keep the order they were written in.

#include <toml++/toml.h>

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "furrow/runtime/config.hpp"

namespace furrow::runtime::config_detail {

enum class NodeKind { boolean, integer, real, string, date, time, date_time, array, table };

/// "boolean", "integer", "real", "string", "array", "table" or "date/time".
std::string_view node_kind_name(NodeKind kind) noexcept;

struct ConfigNode {
  NodeKind kind = NodeKind::table;
  std::string key;                ///< Member name in the parent table; empty for root, elements.
  SourceLocation key_location;    ///< Where the key was written.
  SourceLocation value_location;  ///< Where the value (or the table's header) begins.
  bool boolean_value = false;
  std::int64_t integer_value = 0;
  double real_value = 0.0;
  std::string string_value;
  toml::date date_value{};
  toml::time time_value{};
  toml::date_time date_time_value{};
  std::vector<ConfigNode> children;  ///< Table members in document order, or array elements.

  bool is_table() const noexcept { return kind == NodeKind::table; }
  const ConfigNode* find(std::string_view member) const noexcept;
  ConfigNode* find(std::string_view member) noexcept;
  /// Removes the member named `member`; true when there was one.
  bool erase(std::string_view member);
};

/// Deepest table/array nesting the loader accepts (TOML++ itself allows 256 levels of inline
/// values but recurses without bound on dotted keys).
inline constexpr int kMaxNestingDepth = 128;

/// Converts a parsed TOML table; every location names `file`. Members are sorted by position.
/// Returns false (and leaves `out` partial) when nesting exceeds kMaxNestingDepth.
bool convert_table(const toml::table& table, const std::string& file, ConfigNode& out);
/// Converts one parsed value; `key` is its member name (empty for array elements).
bool convert_value(const toml::node& value, const std::string& file, ConfigNode& out, int depth);

/// Key by key, `top` overrides `base`; tables merge recursively, anything else is replaced.
/// Both must be tables. A merged table takes `top`'s locations.
void merge_into(ConfigNode& base, ConfigNode&& top);

/// Splits "a.b.c" on dots (no quoting: configuration keys are bare keys).
std::vector<std::string_view> split_dotted(std::string_view dotted);
/// Joins a key path for messages; a component that is not a bare key is quoted as TOML would.
std::string join_key(std::string_view prefix, std::string_view member);
/// True when `key` is a non-empty run of A-Z a-z 0-9 _ -.
bool is_bare_key(std::string_view key) noexcept;

}  // namespace furrow::runtime::config_detail
