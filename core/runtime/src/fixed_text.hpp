#pragma once
// Text into a fixed char buffer, cut to fit and NUL-terminated: for messages kept on the tick
// path, where no string may allocate.

#include <algorithm>
#include <array>
#include <cstddef>
#include <string_view>

namespace furrow::runtime {

template <std::size_t size>
void copy_truncated(std::array<char, size>& target, std::string_view text) noexcept {
  const std::size_t length = std::min(text.size(), size - 1);
  std::copy_n(text.data(), length, target.data());
  target[length] = '\0';
}

}  // namespace furrow::runtime
