#pragma once
// What every plugin needs around its schema, once: spec builders (a real with its range and unit,
// an integer, a weight vector, a choice), the defaults of a schema as a parameter set, and the
// checks of a parameter set against its schema with the config loader's wording, each issue
// naming its key. A set the config loader made passes them; a set a test or a tool built by hand
// gets the same refusals.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "furrow/runtime/parameters.hpp"
#include "furrow/runtime/plugin.hpp"

namespace furrow::runtime {

/// Inclusive bounds of a number (each array element for a real array); nullopt: unbounded.
struct ParameterRange {
  std::optional<double> minimum{};
  std::optional<double> maximum{};
};

ParameterSpec real_spec(std::string key, double default_value, ParameterRange range,
                        std::string unit, std::string doc);
ParameterSpec integer_spec(std::string key, std::int64_t default_value, ParameterRange range,
                           std::string doc);
ParameterSpec boolean_spec(std::string key, bool default_value, std::string doc);
/// A free-form string (a file name, an address).
ParameterSpec string_spec(std::string key, std::string default_value, std::string doc);
/// A string that must be one of `choices`.
ParameterSpec choice_spec(std::string key, std::string default_value,
                          std::vector<std::string> choices, std::string doc);
/// A real array of exactly `default_value.size()` entries, each within `range`.
ParameterSpec reals_spec(std::string key, std::vector<double> default_value, ParameterRange range,
                         std::string unit, std::string doc);

/// The default of `spec` as the config loader hands it over (a real declared with an integer
/// default becomes a real); the spec must have one.
ParameterValue default_of(const ParameterSpec& spec);

/// Every default of `schema`: what the config loader hands over for an empty table.
ParameterSet defaults(const ParameterSchema& schema);

/// `parameters` with every absent key that has a default set to it.
ParameterSet with_defaults(const ParameterSchema& schema, const ParameterSet& parameters);

/// The range violation of `value` (written `text`) as the config loader words it ("value 20 is
/// out of range [0, 10]", "value -1 is below the minimum 0", "value nan is not a number");
/// nullopt when it lies within the spec's bounds.
std::optional<std::string> range_violation(const ParameterSpec& spec, double value,
                                           std::string_view text);

/// ""x" is not one of: "a", "b"" when `spec` has choices and `value` is none of them.
std::optional<std::string> choice_violation(const ParameterSpec& spec, std::string_view value);

/// "unknown key; expected one of: a, b" (sorted, each once), or "unknown key; this table takes
/// no keys" when `allowed` is empty.
std::string unknown_key_message(std::vector<std::string> allowed);

/// Every problem of `parameters` against `schema`, each naming its key ("noise.speed_mps",
/// "gnss.dropouts[0].duration_s"): an undeclared key, a value of another type, out of range, not
/// one of the choices, an array of another length, a required key that is absent (keys with a
/// default may be absent); array-of-tables elements are checked against their element schema.
std::vector<ParameterIssue> parameter_issues(const ParameterSchema& schema,
                                             const ParameterSet& parameters);

}  // namespace furrow::runtime
