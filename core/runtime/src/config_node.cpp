#include "config_node.hpp"

#include <algorithm>
#include <climits>
#include <utility>

namespace furrow::runtime::config_detail {

std::string_view node_kind_name(NodeKind kind) noexcept {
  switch (kind) {
    case NodeKind::boolean:
      return "boolean";
    case NodeKind::integer:
      return "integer";
    case NodeKind::real:
      return "real";
    case NodeKind::string:
      return "string";
    case NodeKind::date:
    case NodeKind::time:
    case NodeKind::date_time:
      return "date/time";
    case NodeKind::array:
      return "array";
    case NodeKind::table:
      return "table";
  }
  return "unknown";
}

const ConfigNode* ConfigNode::find(std::string_view member) const noexcept {
  for (const auto& child : children) {
    if (child.key == member) return &child;
  }
  return nullptr;
}

ConfigNode* ConfigNode::find(std::string_view member) noexcept {
  for (auto& child : children) {
    if (child.key == member) return &child;
  }
  return nullptr;
}

bool ConfigNode::erase(std::string_view member) {
  const auto it = std::find_if(children.begin(), children.end(),
                               [&](const ConfigNode& child) { return child.key == member; });
  if (it == children.end()) return false;
  children.erase(it);
  return true;
}

namespace {

int clamp_to_int(toml::source_index index) {
  return index > static_cast<toml::source_index>(INT_MAX) ? INT_MAX : static_cast<int>(index);
}

SourceLocation location_of(const toml::source_region& region, const std::string& file) {
  return SourceLocation{file, clamp_to_int(region.begin.line), clamp_to_int(region.begin.column)};
}

bool position_before(const ConfigNode& a, const ConfigNode& b) {
  if (a.key_location.line != b.key_location.line) return a.key_location.line < b.key_location.line;
  return a.key_location.column < b.key_location.column;
}

bool convert_members(const toml::table& table, const std::string& file, ConfigNode& out,
                     int depth) {
  out.kind = NodeKind::table;
  out.children.reserve(table.size());
  for (auto&& [key, value] : table) {
    ConfigNode child;
    child.key = std::string(key.str());
    child.key_location = location_of(key.source(), file);
    if (!convert_value(value, file, child, depth + 1)) return false;
    out.children.push_back(std::move(child));
  }
  // TOML++ keeps members sorted by name; messages should follow the order of the file.
  std::stable_sort(out.children.begin(), out.children.end(), position_before);
  return true;
}

}  // namespace

bool convert_table(const toml::table& table, const std::string& file, ConfigNode& out) {
  out.key.clear();
  out.key_location = SourceLocation{file, 1, 1};
  out.value_location = SourceLocation{file, 1, 1};
  return convert_members(table, file, out, 0);
}

bool convert_value(const toml::node& value, const std::string& file, ConfigNode& out, int depth) {
  if (depth > kMaxNestingDepth) return false;
  out.value_location = location_of(value.source(), file);
  switch (value.type()) {
    case toml::node_type::table:
      return convert_members(*value.as_table(), file, out, depth);
    case toml::node_type::array: {
      out.kind = NodeKind::array;
      const toml::array& array = *value.as_array();
      out.children.reserve(array.size());
      for (const toml::node& element : array) {
        ConfigNode child;
        child.key_location = location_of(element.source(), file);
        // Like keys, only containers nest: scalars in an array sit at the array's own depth.
        const bool container = element.is_table() || element.is_array();
        if (!convert_value(element, file, child, container ? depth + 1 : depth)) return false;
        out.children.push_back(std::move(child));
      }
      return true;
    }
    case toml::node_type::string:
      out.kind = NodeKind::string;
      out.string_value = value.as_string()->get();
      return true;
    case toml::node_type::integer:
      out.kind = NodeKind::integer;
      out.integer_value = value.as_integer()->get();
      return true;
    case toml::node_type::floating_point:
      out.kind = NodeKind::real;
      out.real_value = value.as_floating_point()->get();
      return true;
    case toml::node_type::boolean:
      out.kind = NodeKind::boolean;
      out.boolean_value = value.as_boolean()->get();
      return true;
    case toml::node_type::date:
      out.kind = NodeKind::date;
      out.date_value = value.as_date()->get();
      return true;
    case toml::node_type::time:
      out.kind = NodeKind::time;
      out.time_value = value.as_time()->get();
      return true;
    case toml::node_type::date_time:
      out.kind = NodeKind::date_time;
      out.date_time_value = value.as_date_time()->get();
      return true;
    case toml::node_type::none:
      break;
  }
  return false;
}

void merge_into(ConfigNode& base, ConfigNode&& top) {
  base.key_location = top.key_location;
  base.value_location = top.value_location;
  for (ConfigNode& member : top.children) {
    ConfigNode* existing = base.find(member.key);
    if (existing == nullptr) {
      base.children.push_back(std::move(member));
    } else if (existing->is_table() && member.is_table()) {
      merge_into(*existing, std::move(member));
    } else {
      *existing = std::move(member);  // Keeps the base's position, takes the new value.
    }
  }
}

std::vector<std::string_view> split_dotted(std::string_view dotted) {
  std::vector<std::string_view> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = dotted.find('.', start);
    parts.push_back(dotted.substr(start, dot == std::string_view::npos ? dot : dot - start));
    if (dot == std::string_view::npos) break;
    start = dot + 1;
  }
  return parts;
}

bool is_bare_key(std::string_view key) noexcept {
  if (key.empty()) return false;
  return std::all_of(key.begin(), key.end(), [](char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '-';
  });
}

std::string join_key(std::string_view prefix, std::string_view member) {
  std::string text(prefix);
  if (!text.empty()) text += '.';
  if (is_bare_key(member)) {
    text += member;
    return text;
  }
  text += '"';
  for (char c : member) {
    if (c == '"' || c == '\\') text += '\\';
    text += c;
  }
  text += '"';
  return text;
}

}  // namespace furrow::runtime::config_detail
