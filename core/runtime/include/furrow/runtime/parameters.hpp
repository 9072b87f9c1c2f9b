#pragma once
// Parameter schemas that plugins declare, and the validated values they receive.
// The config loader checks a TOML table against a schema (type, range, choices, required)
// and fills defaults, so a plugin's configure() only reads values it can trust.

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace furrow::runtime {

class ParameterSet;
class ParameterSchema;

enum class ParameterType {
  boolean,
  integer,
  real,  ///< TOML float or integer.
  string,
  real_array,  ///< TOML array of numbers.
  table_array  ///< TOML array of tables, each validated against `element_schema`.
};

std::string_view parameter_type_name(ParameterType type) noexcept;

using ParameterValue = std::variant<bool, std::int64_t, double, std::string, std::vector<double>,
                                    std::vector<ParameterSet>>;

/// One declared parameter. `key` is dotted relative to the plugin's table
/// ("noise.position_m" is key `position_m` in sub-table `noise`).
struct ParameterSpec {
  std::string key;
  ParameterType type = ParameterType::real;
  /// nullopt: the key is required. No default member initializer: one would instantiate
  /// ParameterValue's destructor here, where ParameterSet is still incomplete (clang rejects it).
  std::optional<ParameterValue> default_value;
  std::optional<double> minimum{};          ///< Inclusive; integer, real, each array element.
  std::optional<double> maximum{};          ///< Inclusive.
  std::optional<std::size_t> array_size{};  ///< Exact length for real_array.
  std::vector<std::string> choices{};       ///< Allowed values for string; empty = any.
  std::string unit{};                       ///< SI unit, "rad", "%", or "" if dimensionless.
  std::string doc{};                        ///< One line.
  std::shared_ptr<const ParameterSchema> element_schema{};  ///< For table_array.
};

class ParameterSchema {
 public:
  /// Adds a parameter; keys must be unique (throws std::invalid_argument otherwise).
  ParameterSchema& add(ParameterSpec spec);
  const std::vector<ParameterSpec>& specs() const noexcept { return specs_; }
  const ParameterSpec* find(std::string_view key) const noexcept;

 private:
  std::vector<ParameterSpec> specs_;
};

/// Validated values by dotted key. Accessors throw std::out_of_range naming the key when it
/// is absent or of another type; they are for setup code, not the tick path.
class ParameterSet {
 public:
  void set(std::string key, ParameterValue value);
  bool contains(std::string_view key) const noexcept;

  bool boolean(std::string_view key) const;
  std::int64_t integer(std::string_view key) const;
  double real(std::string_view key) const;
  const std::string& string(std::string_view key) const;
  const std::vector<double>& reals(std::string_view key) const;
  const std::vector<ParameterSet>& tables(std::string_view key) const;

  const std::map<std::string, ParameterValue, std::less<>>& values() const noexcept {
    return values_;
  }

 private:
  const ParameterValue& at(std::string_view key) const;
  std::map<std::string, ParameterValue, std::less<>> values_;
};

/// Renders a value as TOML would write it (for `furrow describe` and summaries).
std::string to_toml_text(const ParameterValue& value);

}  // namespace furrow::runtime
