#pragma once
// A pre-parse scan of TOML text for key nesting. TOML++ limits nested inline values but builds
// (and destroys) tables for dotted keys and headers recursively, so a few kilobytes of
// `a.a.a...` overflow the stack. This scan measures how deep the keys nest before TOML++ sees
// the text. It counts table levels (an array-of-tables header level counts once, not twice, so
// the true depth is at most twice the count) and is only meant to be right for valid TOML:
// invalid text is left to the parser, and the converter enforces the exact limit.

#include <cstddef>
#include <optional>
#include <string_view>

namespace furrow::runtime::config_detail {

struct NestingViolation {
  std::size_t offset = 0;  ///< Byte offset of the key that nests too deep.
  int depth = 0;           ///< Its depth in tables and arrays (counted up to the violation).
};

/// The first key whose table/array depth exceeds `max_depth`, or nullopt.
std::optional<NestingViolation> find_excessive_nesting(std::string_view text, int max_depth);

}  // namespace furrow::runtime::config_detail
