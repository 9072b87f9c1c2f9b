#include "furrow/runtime/parameter_checks.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "config_text.hpp"

namespace furrow::runtime {

using config_detail::number_text;

ParameterSpec real_spec(std::string key, double default_value, ParameterRange range,
                        std::string unit, std::string doc) {
  return {.key = std::move(key),
          .type = ParameterType::real,
          .default_value = default_value,
          .minimum = range.minimum,
          .maximum = range.maximum,
          .unit = std::move(unit),
          .doc = std::move(doc)};
}

ParameterSpec integer_spec(std::string key, std::int64_t default_value, ParameterRange range,
                           std::string doc) {
  return {.key = std::move(key),
          .type = ParameterType::integer,
          .default_value = default_value,
          .minimum = range.minimum,
          .maximum = range.maximum,
          .doc = std::move(doc)};
}

ParameterSpec boolean_spec(std::string key, bool default_value, std::string doc) {
  return {.key = std::move(key),
          .type = ParameterType::boolean,
          .default_value = default_value,
          .doc = std::move(doc)};
}

ParameterSpec string_spec(std::string key, std::string default_value, std::string doc) {
  return {.key = std::move(key),
          .type = ParameterType::string,
          .default_value = std::move(default_value),
          .doc = std::move(doc)};
}

ParameterSpec choice_spec(std::string key, std::string default_value,
                          std::vector<std::string> choices, std::string doc) {
  ParameterSpec spec = string_spec(std::move(key), std::move(default_value), std::move(doc));
  spec.choices = std::move(choices);
  return spec;
}

ParameterSpec reals_spec(std::string key, std::vector<double> default_value, ParameterRange range,
                         std::string unit, std::string doc) {
  const std::size_t size = default_value.size();
  return {.key = std::move(key),
          .type = ParameterType::real_array,
          .default_value = std::move(default_value),
          .minimum = range.minimum,
          .maximum = range.maximum,
          .array_size = size,
          .unit = std::move(unit),
          .doc = std::move(doc)};
}

ParameterValue default_of(const ParameterSpec& spec) {
  const ParameterValue& value = spec.default_value.value();
  if (spec.type == ParameterType::real) {
    if (const auto* integer = std::get_if<std::int64_t>(&value)) {
      return static_cast<double>(*integer);
    }
  }
  return value;
}

ParameterSet defaults(const ParameterSchema& schema) {
  return with_defaults(schema, ParameterSet{});
}

ParameterSet with_defaults(const ParameterSchema& schema, const ParameterSet& parameters) {
  ParameterSet values = parameters;
  for (const ParameterSpec& spec : schema.specs()) {
    if (spec.default_value && !values.contains(spec.key)) values.set(spec.key, default_of(spec));
  }
  return values;
}

std::optional<std::string> range_violation(const ParameterSpec& spec, double value,
                                           std::string_view text) {
  if (std::isnan(value)) return "value nan is not a number";
  const bool below = spec.minimum && value < *spec.minimum;
  const bool above = spec.maximum && value > *spec.maximum;
  if (!below && !above) return std::nullopt;
  const std::string shown(text);
  if (spec.minimum && spec.maximum) {
    return "value " + shown + " is out of range [" + number_text(*spec.minimum) + ", " +
           number_text(*spec.maximum) + "]";
  }
  if (below) return "value " + shown + " is below the minimum " + number_text(*spec.minimum);
  return "value " + shown + " is above the maximum " + number_text(*spec.maximum);
}

std::optional<std::string> choice_violation(const ParameterSpec& spec, std::string_view value) {
  if (spec.choices.empty() ||
      std::find(spec.choices.begin(), spec.choices.end(), value) != spec.choices.end()) {
    return std::nullopt;
  }
  std::string choices;
  for (std::size_t i = 0; i < spec.choices.size(); ++i) {
    choices += (i ? ", " : "") + config_detail::quoted(spec.choices[i]);
  }
  return config_detail::quoted(value) + " is not one of: " + choices;
}

std::string unknown_key_message(std::vector<std::string> allowed) {
  if (allowed.empty()) return "unknown key; this table takes no keys";
  std::sort(allowed.begin(), allowed.end());
  allowed.erase(std::unique(allowed.begin(), allowed.end()), allowed.end());
  std::string text = "unknown key; expected one of: ";
  for (std::size_t i = 0; i < allowed.size(); ++i) text += (i ? ", " : "") + allowed[i];
  return text;
}

namespace {

std::string_view value_kind_name(const ParameterValue& value) {
  constexpr std::string_view kNames[] = {"boolean", "integer", "real",
                                         "string",  "array",   "array of tables"};
  return kNames[value.index()];
}

/// The names a table at `key`'s level takes: the next dotted part of every key sharing its
/// prefix ("noise." for "noise.positon_m").
std::vector<std::string> names_beside(const ParameterSchema& schema, std::string_view key) {
  const std::size_t dot = key.rfind('.');
  const std::string_view prefix = dot == std::string_view::npos ? "" : key.substr(0, dot + 1);
  std::vector<std::string> names;
  for (const ParameterSpec& spec : schema.specs()) {
    const std::string_view other = spec.key;
    if (other.substr(0, prefix.size()) != prefix) continue;
    const std::string_view rest = other.substr(prefix.size());
    names.emplace_back(rest.substr(0, rest.find('.')));
  }
  return names;
}

class SetChecker {
 public:
  explicit SetChecker(std::vector<ParameterIssue>& issues) : issues_(issues) {}

  void check(const ParameterSchema& schema, const ParameterSet& parameters,
             const std::string& prefix) {
    for (const ParameterSpec& spec : schema.specs()) {
      if (parameters.contains(spec.key) || spec.default_value) continue;
      add(prefix + spec.key, "missing required key (" +
                                 std::string(parameter_type_name(spec.type)) +
                                 (spec.unit.empty() ? "" : ", " + spec.unit) + "): " + spec.doc);
    }
    for (const auto& [key, value] : parameters.values()) {
      const ParameterSpec* spec = schema.find(key);
      if (spec == nullptr) {
        add(prefix + key, unknown_key_message(names_beside(schema, key)));
      } else {
        check_value(*spec, value, prefix + key);
      }
    }
  }

 private:
  void add(std::string key, std::string message) {
    issues_.push_back({std::move(key), std::move(message)});
  }

  void check_number(const ParameterSpec& spec, double value, std::string_view text,
                    const std::string& key) {
    if (auto violation = range_violation(spec, value, text)) add(key, std::move(*violation));
  }

  void check_reals(const ParameterSpec& spec, const std::vector<double>& values,
                   const std::string& key) {
    if (spec.array_size && values.size() != *spec.array_size) {
      add(key, "expected " + std::to_string(*spec.array_size) + " elements, got " +
                   std::to_string(values.size()));
    }
    for (std::size_t i = 0; i < values.size(); ++i) {
      check_number(spec, values[i], number_text(values[i]), key + "[" + std::to_string(i) + "]");
    }
  }

  void check_tables(const ParameterSpec& spec, const std::vector<ParameterSet>& tables,
                    const std::string& key) {
    if (spec.array_size && tables.size() != *spec.array_size) {
      add(key, "expected " + std::to_string(*spec.array_size) + " elements, got " +
                   std::to_string(tables.size()));
    }
    for (std::size_t i = 0; i < tables.size(); ++i) {
      check(*spec.element_schema, tables[i], key + "[" + std::to_string(i) + "].");
    }
  }

  void check_value(const ParameterSpec& spec, const ParameterValue& value, const std::string& key) {
    const auto* integer = std::get_if<std::int64_t>(&value);
    switch (spec.type) {
      case ParameterType::boolean:
        if (std::holds_alternative<bool>(value)) return;
        break;
      case ParameterType::integer:
        if (integer == nullptr) break;
        return check_number(spec, static_cast<double>(*integer), number_text(*integer), key);
      case ParameterType::real:
        if (integer != nullptr) {
          return check_number(spec, static_cast<double>(*integer), number_text(*integer), key);
        }
        if (const auto* real = std::get_if<double>(&value)) {
          return check_number(spec, *real, number_text(*real), key);
        }
        break;
      case ParameterType::string:
        if (const auto* text = std::get_if<std::string>(&value)) {
          if (auto violation = choice_violation(spec, *text)) add(key, std::move(*violation));
          return;
        }
        break;
      case ParameterType::real_array:
        if (const auto* reals = std::get_if<std::vector<double>>(&value)) {
          return check_reals(spec, *reals, key);
        }
        break;
      case ParameterType::table_array:
        if (const auto* tables = std::get_if<std::vector<ParameterSet>>(&value)) {
          return check_tables(spec, *tables, key);
        }
        break;
    }
    add(key, "expected " + std::string(parameter_type_name(spec.type)) + ", got " +
                 std::string(value_kind_name(value)));
  }

  std::vector<ParameterIssue>& issues_;
};

}  // namespace

std::vector<ParameterIssue> parameter_issues(const ParameterSchema& schema,
                                             const ParameterSet& parameters) {
  std::vector<ParameterIssue> issues;
  SetChecker(issues).check(schema, parameters, "");
  return issues;
}

}  // namespace furrow::runtime
