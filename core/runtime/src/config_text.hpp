#pragma once
// Text for configuration messages: numbers in their shortest round-trip form, quoted strings.

#include <cstdint>
#include <string>
#include <string_view>

namespace furrow::runtime::config_detail {

/// Shortest text that reads back as the same double: 0.5, -1, 1e+20, inf, nan.
std::string number_text(double value);
std::string number_text(std::int64_t value);
/// `text` in double quotes with '"', '\\' and control characters escaped.
std::string quoted(std::string_view text);
/// True when `text` is well-formed UTF-8 (no overlong forms, surrogates or values > U+10FFFF).
bool is_valid_utf8(std::string_view text) noexcept;

}  // namespace furrow::runtime::config_detail
