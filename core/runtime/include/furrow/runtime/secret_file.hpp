#pragma once
// Key files: a secret of a fixed size in a file only its owner may read or write. Shared by
// the config check (`furrow check`, `furrow run`), the udp driver and the vehicle emulator,
// so all three refuse the same files with the same words.

#include <cstdint>
#include <filesystem>
#include <span>

#include "furrow/runtime/status.hpp"

namespace furrow::runtime {

/// Reads exactly `secret.size()` bytes from `file`. Refuses, with a message naming the file:
/// a file that cannot be opened (missing, unreadable), anything but a regular file, a mode
/// with any group or other permission bit, and a size other than `secret.size()`. On failure
/// `secret` is zeroed.
Status read_secret_file(const std::filesystem::path& file, std::span<std::uint8_t> secret);

/// `file` made absolute against `base_directory` when relative.
std::filesystem::path resolve_against(const std::filesystem::path& file,
                                      const std::filesystem::path& base_directory);

}  // namespace furrow::runtime
