#pragma once
// Small helpers the estimator plugins share to declare and read their parameters, so that every
// real parameter (and every measurement standard deviation of the paper, Sec. III-A) is
// declared the same way.

#include <cstdint>
#include <optional>
#include <string>

#include "furrow/runtime/parameters.hpp"

namespace furrow::estimators {

/// Smallest standard deviation a schema accepts by default (weights stay below 1e12).
inline constexpr double kMinSigma = 1e-6;

/// A real parameter with a default, an inclusive range (no maximum when nullopt), a unit and a
/// one-line doc.
runtime::ParameterSpec real_spec(const char* key, double default_value, double minimum,
                                 std::optional<double> maximum, const char* unit, const char* doc);

/// A measurement standard deviation: a real >= `minimum` (> 0, so that its weight sigma^-2 is
/// finite) with no upper bound.
runtime::ParameterSpec sigma_spec(const char* key, double default_value, double minimum,
                                  const char* unit, const char* doc);

/// The value of `key`, or `fallback` when the set does not hold it. Throw std::out_of_range when
/// the key holds another type.
double real_or(const runtime::ParameterSet& set, const char* key, double fallback);
bool boolean_or(const runtime::ParameterSet& set, const char* key, bool fallback);
std::int64_t integer_or(const runtime::ParameterSet& set, const char* key, std::int64_t fallback);
std::string string_or(const runtime::ParameterSet& set, const char* key,
                      const std::string& fallback);

}  // namespace furrow::estimators
