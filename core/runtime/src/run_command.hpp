#pragma once
// `furrow run`: assemble, create and configure the plugins, run the loop, write the outputs.

#include <filesystem>
#include <string>
#include <vector>

namespace furrow::runtime {

struct RunCommandOptions {
  std::filesystem::path config_path;
  std::filesystem::path output_directory;  ///< Empty: runs/<config stem>.
  std::vector<std::string> overrides;
  bool quiet = false;  ///< No result table.
};

int run_command(const RunCommandOptions& options);

}  // namespace furrow::runtime
