#include "furrow/estimators/parameter_helpers.hpp"

namespace furrow::estimators {

runtime::ParameterSpec real_spec(const char* key, double default_value, double minimum,
                                 std::optional<double> maximum, const char* unit, const char* doc) {
  return runtime::ParameterSpec{.key = key,
                                .type = runtime::ParameterType::real,
                                .default_value = default_value,
                                .minimum = minimum,
                                .maximum = maximum,
                                .unit = unit,
                                .doc = doc};
}

runtime::ParameterSpec sigma_spec(const char* key, double default_value, double minimum,
                                  const char* unit, const char* doc) {
  return real_spec(key, default_value, minimum, std::nullopt, unit, doc);
}

double real_or(const runtime::ParameterSet& set, const char* key, double fallback) {
  return set.contains(key) ? set.real(key) : fallback;
}

bool boolean_or(const runtime::ParameterSet& set, const char* key, bool fallback) {
  return set.contains(key) ? set.boolean(key) : fallback;
}

std::int64_t integer_or(const runtime::ParameterSet& set, const char* key, std::int64_t fallback) {
  return set.contains(key) ? set.integer(key) : fallback;
}

std::string string_or(const runtime::ParameterSet& set, const char* key,
                      const std::string& fallback) {
  return set.contains(key) ? set.string(key) : fallback;
}

}  // namespace furrow::estimators
