// ConfigDocument::validate and check_top_level: a table checked against a parameter schema,
// every problem reported (not just the first), values returned with defaults filled in.
#include <algorithm>
#include <cmath>
#include <utility>

#include "config_document_impl.hpp"
#include "config_node.hpp"
#include "config_text.hpp"
#include "furrow/runtime/parameter_checks.hpp"

namespace furrow::runtime {
namespace {

using config_detail::ConfigNode;
using config_detail::join_key;
using config_detail::node_kind_name;
using config_detail::NodeKind;
using config_detail::number_text;

// The schema's dotted keys as a tree of tables: "noise.position_m" is leaf `position_m` in
// level `noise`.
struct SchemaLevel {
  std::string name;
  std::vector<std::pair<std::string, const ParameterSpec*>> leaves;
  std::vector<SchemaLevel> levels;

  static SchemaLevel build(const ParameterSchema& schema) {
    SchemaLevel top;
    for (const ParameterSpec& spec : schema.specs()) {
      const auto parts = config_detail::split_dotted(spec.key);
      SchemaLevel* level = &top;
      for (std::size_t i = 0; i + 1 < parts.size(); ++i) level = &level->sub_level(parts[i]);
      level->leaves.emplace_back(std::string(parts.back()), &spec);
    }
    return top;
  }

  SchemaLevel& sub_level(std::string_view level_name) {
    for (SchemaLevel& level : levels) {
      if (level.name == level_name) return level;
    }
    levels.push_back(SchemaLevel{std::string(level_name), {}, {}});
    return levels.back();
  }
  const ParameterSpec* leaf(std::string_view leaf_name) const {
    for (const auto& [name, spec] : leaves) {
      if (name == leaf_name) return spec;
    }
    return nullptr;
  }
  const SchemaLevel* level(std::string_view level_name) const {
    for (const SchemaLevel& level : levels) {
      if (level.name == level_name) return &level;
    }
    return nullptr;
  }
};

std::string got(const ConfigNode& node) {
  return std::string(node_kind_name(node.kind));
}

class TableValidator {
 public:
  explicit TableValidator(std::vector<ConfigError>& errors) : errors_(errors) {}

  /// Checks `table` (null when absent; `where` then locates missing keys) at `path` against
  /// `level`, writing values as `prefix` + name into `out`.
  void validate_level(const SchemaLevel& level, const ConfigNode* table,
                      const SourceLocation& where, const std::string& path,
                      const std::string& prefix, ParameterSet& out,
                      std::span<const std::string_view> reserved, bool report_missing) {
    // Missing keys first: they point at the table itself, which precedes its members.
    for (const auto& [name, spec] : level.leaves) {
      if (table != nullptr && table->find(name) != nullptr) continue;
      if (spec->default_value) {
        out.set(prefix + name, default_of(*spec));
      } else if (report_missing) {
        add(where, join_key(path, name),
            "missing required key (" + std::string(parameter_type_name(spec->type)) +
                (spec->unit.empty() ? "" : ", " + spec->unit) + "): " + spec->doc);
      }
    }
    for (const SchemaLevel& sub : level.levels) {
      if (table != nullptr && table->find(sub.name) != nullptr) continue;
      validate_level(sub, nullptr, where, join_key(path, sub.name), prefix + sub.name + ".", out,
                     {}, report_missing);
    }
    if (table == nullptr) return;

    for (const ConfigNode& member : table->children) {
      const std::string member_path = join_key(path, member.key);
      if (std::find(reserved.begin(), reserved.end(), member.key) != reserved.end()) continue;
      if (const ParameterSpec* spec = level.leaf(member.key)) {
        if (auto value = check_value(*spec, member, member_path)) {
          out.set(prefix + member.key, std::move(*value));
        } else if (spec->default_value) {
          out.set(prefix + member.key, default_of(*spec));
        }
      } else if (const SchemaLevel* sub = level.level(member.key)) {
        const bool is_table = member.is_table();
        if (!is_table)
          add(member.value_location, member_path, "expected table, got " + got(member));
        validate_level(*sub, is_table ? &member : nullptr, member.value_location, member_path,
                       prefix + member.key + ".", out, {}, is_table);
      } else {
        std::vector<std::string> allowed(reserved.begin(), reserved.end());
        for (const auto& [name, spec] : level.leaves) allowed.push_back(name);
        for (const SchemaLevel& sub_level : level.levels) allowed.push_back(sub_level.name);
        add(member.key_location, member_path, unknown_key_message(std::move(allowed)));
      }
    }
  }

 private:
  void add(const SourceLocation& where, std::string key_path, std::string message) {
    errors_.push_back(ConfigError{where, std::move(key_path), std::move(message)});
  }

  void type_error(const ParameterSpec& spec, const ConfigNode& node, const std::string& path) {
    add(node.value_location, path,
        "expected " + std::string(parameter_type_name(spec.type)) + ", got " + got(node));
  }

  // Appends a range error when `value` (rendered as `text`) violates the spec's bounds.
  bool in_range(const ParameterSpec& spec, double value, const std::string& text,
                const ConfigNode& node, const std::string& path) {
    std::optional<std::string> violation = range_violation(spec, value, text);
    if (violation) add(node.value_location, path, std::move(*violation));
    return !violation;
  }

  bool size_matches(const ParameterSpec& spec, const ConfigNode& node, const std::string& path) {
    if (!spec.array_size || node.children.size() == *spec.array_size) return true;
    add(node.value_location, path,
        "expected " + std::to_string(*spec.array_size) + " elements, got " +
            std::to_string(node.children.size()));
    return false;
  }

  std::optional<double> real_of(const ParameterSpec& spec, const ConfigNode& node,
                                const std::string& path) {
    double value = 0.0;
    std::string text;
    if (node.kind == NodeKind::real) {
      value = node.real_value;
      text = number_text(value);
    } else if (node.kind == NodeKind::integer) {
      value = static_cast<double>(node.integer_value);
      text = number_text(node.integer_value);
    } else {
      add(node.value_location, path, "expected real, got " + got(node));
      return std::nullopt;
    }
    if (!in_range(spec, value, text, node, path)) return std::nullopt;
    return value;
  }

  std::optional<ParameterValue> check_value(const ParameterSpec& spec, const ConfigNode& node,
                                            const std::string& path) {
    switch (spec.type) {
      case ParameterType::boolean:
        if (node.kind != NodeKind::boolean) break;
        return node.boolean_value;
      case ParameterType::integer:
        if (node.kind != NodeKind::integer) break;
        if (!in_range(spec, static_cast<double>(node.integer_value),
                      number_text(node.integer_value), node, path)) {
          return std::nullopt;
        }
        return node.integer_value;
      case ParameterType::real:
        if (node.kind != NodeKind::real && node.kind != NodeKind::integer) break;
        if (auto value = real_of(spec, node, path)) return *value;
        return std::nullopt;
      case ParameterType::string: {
        if (node.kind != NodeKind::string) break;
        if (auto violation = choice_violation(spec, node.string_value)) {
          add(node.value_location, path, std::move(*violation));
          return std::nullopt;
        }
        return node.string_value;
      }
      case ParameterType::real_array: {
        if (node.kind != NodeKind::array) break;
        bool valid = size_matches(spec, node, path);
        std::vector<double> values;
        values.reserve(node.children.size());
        for (std::size_t i = 0; i < node.children.size(); ++i) {
          const auto value = real_of(spec, node.children[i], path + "[" + std::to_string(i) + "]");
          if (value) values.push_back(*value);
          valid = valid && value.has_value();
        }
        if (!valid) return std::nullopt;
        return values;
      }
      case ParameterType::table_array: {
        if (node.kind != NodeKind::array) break;
        bool valid = size_matches(spec, node, path);
        const SchemaLevel element_level = SchemaLevel::build(*spec.element_schema);
        std::vector<ParameterSet> elements;
        elements.reserve(node.children.size());
        for (std::size_t i = 0; i < node.children.size(); ++i) {
          const ConfigNode& element = node.children[i];
          const std::string element_path = path + "[" + std::to_string(i) + "]";
          if (!element.is_table()) {
            add(element.value_location, element_path, "expected table, got " + got(element));
            valid = false;
            continue;
          }
          const std::size_t errors_before = errors_.size();
          ParameterSet values;
          validate_level(element_level, &element, element.value_location, element_path, "", values,
                         {}, true);
          valid = valid && errors_.size() == errors_before;
          elements.push_back(std::move(values));
        }
        if (!valid) return std::nullopt;
        return elements;
      }
    }
    type_error(spec, node, path);
    return std::nullopt;
  }

  std::vector<ConfigError>& errors_;
};

}  // namespace

ParameterSet ConfigDocument::validate(std::string_view table_key, const ParameterSchema& schema,
                                      std::vector<ConfigError>& errors,
                                      std::span<const std::string_view> reserved_keys) const {
  const SchemaLevel level = SchemaLevel::build(schema);
  TableValidator validator(errors);
  ParameterSet values;
  std::string path;
  for (const std::string_view part : config_detail::split_dotted(table_key)) {
    if (!part.empty()) path = join_key(path, part);
  }
  const ConfigNode* table = impl_->find(table_key);
  if (table == nullptr) {
    // Missing keys of an absent table point at its nearest enclosing table that exists.
    SourceLocation where = impl_->main_file_start();
    const auto parts = config_detail::split_dotted(table_key);
    const ConfigNode* enclosing = &impl_->root;
    for (const std::string_view part : parts) {
      const ConfigNode* next = enclosing->is_table() ? enclosing->find(part) : nullptr;
      if (next == nullptr || !next->is_table()) break;
      enclosing = next;
      where = next->value_location;
    }
    validator.validate_level(level, nullptr, where, path, "", values, reserved_keys, true);
  } else if (!table->is_table()) {
    errors.push_back(
        ConfigError{table->value_location, path, "expected table, got " + got(*table)});
    validator.validate_level(level, nullptr, table->value_location, path, "", values, reserved_keys,
                             false);
  } else {
    validator.validate_level(level, table, table->value_location, path, "", values, reserved_keys,
                             true);
  }
  return values;
}

void ConfigDocument::check_top_level(std::span<const std::string_view> allowed,
                                     std::vector<ConfigError>& errors) const {
  std::vector<std::string> allowed_names(allowed.begin(), allowed.end());
  allowed_names.emplace_back("scenario");
  for (const ConfigNode& member : impl_->root.children) {
    if (std::find(allowed_names.begin(), allowed_names.end(), member.key) != allowed_names.end()) {
      continue;
    }
    errors.push_back(ConfigError{member.key_location, join_key("", member.key),
                                 unknown_key_message(allowed_names)});
  }
}

}  // namespace furrow::runtime
