#pragma once
// The loaders under fuzz read files, so each input is written to one scratch file per process
// (in the temporary directory, named by the pid) and the loader is pointed at it.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace furrow::fuzz {

inline std::filesystem::path write_input_file(const std::uint8_t* data, std::size_t size,
                                              const char* extension) {
  static const std::filesystem::path path = std::filesystem::temp_directory_path() /
                                            ("furrow-fuzz-" + std::to_string(getpid()) + extension);
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

/// A broken property: abort, so libFuzzer records the input as a crash.
inline void require(bool condition) {
  if (!condition) __builtin_trap();
}

}  // namespace furrow::fuzz
