#include "furrow/text/text_format.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace furrow::text {

namespace {
std::string shortest(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

std::string toml_float(double value) {
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  if (std::isnan(value)) return "nan";
  char buffer[32];
  // Whole numbers of ordinary size read best as "100.0", not "1e+02".
  if (std::abs(value) < 1e15 && value == std::floor(value)) {
    std::snprintf(buffer, sizeof buffer, "%.1f", value);
    return buffer;
  }
  // Otherwise the fewest digits that read back the same.
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buffer, sizeof buffer, "%.*g", precision, value);
    if (std::strtod(buffer, nullptr) == value) break;
  }
  std::string text = buffer;
  if (text.find_first_of(".eEn") == std::string::npos) text += ".0";
  return text;
}

/// `text` in double quotes, backslash-escaped as TOML and JSON share it.
std::string escaped(std::string_view text, bool escape_delete, const char* unicode_format) {
  std::string out = "\"";
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (byte < 0x20 || (escape_delete && byte == 0x7f)) {
      char escape[8];
      std::snprintf(escape, sizeof escape, unicode_format, byte);
      out += escape;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string csv_field(std::string_view text) {
  if (text.find_first_of(",\"\n") == std::string_view::npos) return std::string(text);
  std::string out = "\"";
  for (const char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}
}  // namespace

std::string number_text(double value, NumberStyle style) {
  return style == NumberStyle::toml ? toml_float(value) : shortest(value);
}

std::string number_text(std::int64_t value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

std::string quoted(std::string_view text, QuoteStyle style) {
  switch (style) {
    case QuoteStyle::toml:
      return escaped(text, true, "\\u%04X");
    case QuoteStyle::json:
      return escaped(text, false, "\\u%04x");
    case QuoteStyle::csv_field:
      return csv_field(text);
    case QuoteStyle::single:
      break;
  }
  return "'" + std::string(text) + "'";
}

}  // namespace furrow::text
