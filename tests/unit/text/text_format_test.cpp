// core/text: one number formatter and one quoting, the style picked by the format the text goes
// into; each style reads back (numbers) or escapes (strings) as that format requires.
#include "furrow/text/text_format.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>

namespace furrow::text {
namespace {

TEST(TextFormat, ShortestNumbersReadBackExactly) {
  EXPECT_EQ(number_text(0.5), "0.5");
  EXPECT_EQ(number_text(-1.0), "-1");
  EXPECT_EQ(number_text(1e-4), "1e-04");
  EXPECT_EQ(number_text(1e20), "1e+20");
  EXPECT_EQ(number_text(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(number_text(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(number_text(std::nan("")), "nan");
  EXPECT_EQ(number_text(std::int64_t{-47}), "-47");
  for (const double value : {0.1, 1.0 / 3.0, 6.02214076e23, -2.2250738585072014e-308}) {
    EXPECT_EQ(std::strtod(number_text(value).c_str(), nullptr), value) << value;
  }
}

TEST(TextFormat, TomlNumbersAreFloatsThatReadBackExactly) {
  EXPECT_EQ(number_text(100.0, NumberStyle::toml), "100.0");
  EXPECT_EQ(number_text(-3.0, NumberStyle::toml), "-3.0");
  EXPECT_EQ(number_text(1e-4, NumberStyle::toml), "0.0001");
  EXPECT_EQ(number_text(1e-6, NumberStyle::toml), "1e-06");
  EXPECT_EQ(number_text(0.349065850398866, NumberStyle::toml), "0.349065850398866");
  EXPECT_EQ(number_text(1e15, NumberStyle::toml), "1e+15");
  EXPECT_EQ(number_text(std::numeric_limits<double>::infinity(), NumberStyle::toml), "inf");
  for (const double value : {0.1, 1.0 / 3.0, 6.02214076e23, 123456789.125}) {
    const std::string text = number_text(value, NumberStyle::toml);
    EXPECT_EQ(std::strtod(text.c_str(), nullptr), value) << text;
    // Negative control of the style: shortest writes a whole number as a TOML integer.
    EXPECT_NE(text.find_first_of(".e"), std::string::npos) << text;
  }
  EXPECT_EQ(number_text(100.0).find('.'), std::string::npos);
}

TEST(TextFormat, EachQuoteStyleEscapesAsItsFormatRequires) {
  const std::string text = "a\"b\\c\nd\te\x01\x7f";
  EXPECT_EQ(quoted(text, QuoteStyle::toml), "\"a\\\"b\\\\c\\nd\\te\\u0001\\u007F\"");
  EXPECT_EQ(quoted(text, QuoteStyle::json), "\"a\\\"b\\\\c\\nd\\te\\u0001\x7f\"");
  EXPECT_EQ(quoted("plain", QuoteStyle::csv_field), "plain");
  EXPECT_EQ(quoted("a,b", QuoteStyle::csv_field), "\"a,b\"");
  EXPECT_EQ(quoted("say \"hi\"", QuoteStyle::csv_field), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(quoted("line\nbreak", QuoteStyle::csv_field), "\"line\nbreak\"");
  EXPECT_EQ(quoted("Curve", QuoteStyle::single), "'Curve'");
  EXPECT_EQ(quoted("", QuoteStyle::toml), "\"\"");
}

}  // namespace
}  // namespace furrow::text
