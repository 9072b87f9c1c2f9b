#pragma once
// Numbers and strings as text, once for every floor. The format a text goes into picks the
// style: a message or a config's shortest number, a TOML float; a TOML, JSON, CSV or message
// quoting.

#include <cstdint>
#include <string>
#include <string_view>

namespace furrow::text {

enum class NumberStyle {
  /// The shortest text that reads back as the same double: 0.5, -1, 1e-04, 1e+20, inf, nan.
  shortest,
  /// A TOML float that reads back as the same double: whole numbers below 1e15 as "100.0",
  /// others in the fewest %g digits that read back, ".0" appended where they would read as an
  /// integer ("inf", "-inf", "nan" as TOML spells them).
  toml,
};

std::string number_text(double value, NumberStyle style = NumberStyle::shortest);
std::string number_text(std::int64_t value);

enum class QuoteStyle {
  /// A TOML basic string: "...", with '"', '\\', \n, \t escaped and other control characters
  /// (and DEL) as \uXXXX. The config loader's messages quote values this way.
  toml,
  /// A JSON string: as toml, but DEL as is and \u00xx in lower case.
  json,
  /// A CSV field (RFC 4180): as is, or in double quotes with '"' doubled when it holds a comma,
  /// a quote or a newline.
  csv_field,
  /// In single quotes, unescaped: a CSV cell's text named in a message.
  single,
};

std::string quoted(std::string_view text, QuoteStyle style);

}  // namespace furrow::text
