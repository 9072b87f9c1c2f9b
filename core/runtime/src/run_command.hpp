#pragma once
// `furrow run`: assemble, create and configure the plugins, run the loop, write the outputs.

#include <filesystem>
#include <string>
#include <vector>

#include "furrow/runtime/control_loop.hpp"
#include "furrow/runtime/run_summary.hpp"

namespace furrow::runtime {

struct RunCommandOptions {
  std::filesystem::path config_path;
  std::filesystem::path output_directory;  ///< Empty: runs/<config stem>.
  std::vector<std::string> overrides;
  bool quiet = false;  ///< No result table, no output paths.
  bool plot = false;   ///< Draw the run's figures into <output>/plots at the end.
  bool force = false;  ///< An existing non-empty output directory may be reused.
};

/// What a finished run measured, for callers that aggregate runs (furrow bench).
struct RunRecord {
  RunIdentity identity;
  RunReport report;
};

/// Returns the exit code; fills `record` when the loop ran.
int run_command(const RunCommandOptions& options, RunRecord* record = nullptr);

}  // namespace furrow::runtime
