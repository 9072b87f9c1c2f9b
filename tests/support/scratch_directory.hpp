#pragma once
// An empty directory of the test's own under the system's temporary folder, and a file's text.

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace furrow::testing {

/// <tmp>/furrow-<name>-<pid>, emptied: ctest runs test cases as separate processes at once.
inline std::filesystem::path fresh_directory(const std::string& name) {
  const std::filesystem::path path = std::filesystem::temp_directory_path() /
                                     ("furrow-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(path);
  std::filesystem::create_directories(path);
  return path;
}

inline std::string text_of(const std::filesystem::path& path) {
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

}  // namespace furrow::testing
