#include "config_override.hpp"

#include <utility>

#include "config_nesting_scan.hpp"
#include "config_text.hpp"

namespace furrow::runtime::config_detail {
namespace {

bool is_blank(char c) {
  return c == ' ' || c == '\t';
}

// Byte range [begin, end) of `text` without surrounding blanks.
std::pair<std::size_t, std::size_t> trimmed(std::string_view text, std::size_t begin,
                                            std::size_t end) {
  while (begin < end && is_blank(text[begin])) ++begin;
  while (end > begin && is_blank(text[end - 1])) --end;
  return {begin, end};
}

SourceLocation command_line(int index, std::size_t offset) {
  return SourceLocation{std::string(kCommandLine), index, static_cast<int>(offset) + 1};
}

ConfigError malformed(std::string_view text, int index) {
  return ConfigError{command_line(index, 0), "",
                     "malformed override " + quoted(text) + "; expected dotted.key=value"};
}

// Shifts the locations of a value parsed from "v = <value>" to columns of the override text.
void relocate(ConfigNode& node, int index, std::size_t value_offset) {
  constexpr int kPrefixColumns = 4;  // "v = "
  auto shift = [&](SourceLocation& where) {
    const int column = where.line == 1 && where.column > kPrefixColumns
                           ? where.column - kPrefixColumns - 1 + static_cast<int>(value_offset)
                           : static_cast<int>(value_offset);
    where = command_line(index, static_cast<std::size_t>(column));
  };
  shift(node.key_location);
  shift(node.value_location);
  for (ConfigNode& child : node.children) relocate(child, index, value_offset);
}

ConfigNode parse_value(std::string_view text, std::size_t begin, std::size_t end, int index) {
  const std::string_view value_text = text.substr(begin, end - begin);
  ConfigNode node;
  const std::string document = "v = " + std::string(value_text);
  try {
    const toml::table parsed = toml::parse(document, kCommandLine);
    const toml::node* value = parsed.get("v");
    if (parsed.size() == 1 && value != nullptr &&
        convert_value(*value, std::string(kCommandLine), node, 1)) {
      relocate(node, index, begin);
      return node;
    }
  } catch (const std::exception&) {
    // Not a TOML value: taken as a bare string below.
  }
  node = ConfigNode{};
  node.kind = NodeKind::string;
  node.string_value = std::string(value_text);
  node.value_location = command_line(index, begin);
  return node;
}

}  // namespace

OverrideParseResult parse_override(std::string_view text, int index) {
  OverrideParseResult result;
  const std::size_t equals = text.find('=');
  if (equals == std::string_view::npos) {
    result.error = malformed(text, index);
    return result;
  }
  ParsedOverride parsed;
  std::size_t key_start = 0;
  std::size_t first_key_column = std::string_view::npos;
  while (true) {
    const std::size_t dot = text.find('.', key_start);
    const std::size_t part_end = dot == std::string_view::npos || dot > equals ? equals : dot;
    const auto [begin, end] = trimmed(text, key_start, part_end);
    const std::string_view part = text.substr(begin, end - begin);
    if (!is_bare_key(part)) {
      result.error = malformed(text, index);
      return result;
    }
    if (first_key_column == std::string_view::npos) first_key_column = begin;
    parsed.key_path.emplace_back(part);
    if (part_end == equals) break;
    key_start = part_end + 1;
  }
  const auto [value_begin, value_end] = trimmed(text, equals + 1, text.size());
  const std::string_view raw_value = text.substr(value_begin, value_end - value_begin);
  std::string key;
  for (const auto& part : parsed.key_path) key = join_key(key, part);
  if (!is_valid_utf8(raw_value)) {
    result.error =
        ConfigError{command_line(index, value_begin), key, "override value is not valid UTF-8"};
    return result;
  }
  // The same depth limit as for files; the parser must not see deeper dotted keys either.
  const int key_depth = static_cast<int>(parsed.key_path.size());
  if (key_depth > kMaxNestingDepth ||
      find_excessive_nesting("v = " + std::string(raw_value), kMaxNestingDepth - key_depth + 1)) {
    result.error = ConfigError{
        command_line(index, first_key_column), key,
        "override nested more than " + std::to_string(kMaxNestingDepth) + " levels deep"};
    return result;
  }
  parsed.value = parse_value(text, value_begin, value_end, index);
  parsed.value.key = parsed.key_path.back();
  parsed.value.key_location = command_line(index, first_key_column);
  result.override_value = std::move(parsed);
  return result;
}

std::optional<ConfigError> apply_override(ConfigNode& root, ParsedOverride&& override_value) {
  ConfigNode* table = &root;
  std::string path;
  const auto& keys = override_value.key_path;
  const SourceLocation& where = override_value.value.key_location;
  for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
    path = join_key(path, keys[i]);
    ConfigNode* next = table->find(keys[i]);
    if (next == nullptr) {
      ConfigNode created;
      created.kind = NodeKind::table;
      created.key = keys[i];
      created.key_location = where;
      created.value_location = where;
      table->children.push_back(std::move(created));
      next = &table->children.back();
    } else if (!next->is_table()) {
      std::string full = path;
      for (std::size_t k = i + 1; k < keys.size(); ++k) full = join_key(full, keys[k]);
      return ConfigError{where, full,
                         "cannot set a key inside " + path + ", which is " +
                             std::string(node_kind_name(next->kind)) + ", not a table"};
    }
    table = next;
  }
  if (ConfigNode* existing = table->find(keys.back())) {
    // A table given with --set ('run={period_s=0.1}') extends the existing one key by key, as a
    // file extends its scenario: replacing it would silently drop the keys it does not name.
    if (existing->is_table() && override_value.value.is_table()) {
      merge_into(*existing, std::move(override_value.value));
    } else {
      *existing = std::move(override_value.value);
    }
  } else {
    table->children.push_back(std::move(override_value.value));
  }
  return std::nullopt;
}

}  // namespace furrow::runtime::config_detail
