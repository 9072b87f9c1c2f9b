#pragma once
// `furrow compare` and `furrow plot`: run configs (or take existing run directories) and hand
// them to the results scripts (share/furrow/plot) for the paper's tables and Fig. 4.

#include <filesystem>
#include <string>
#include <vector>

namespace furrow::runtime {

/// argv after the command word. Returns furrow's exit code.
int compare_cli(const std::vector<std::string>& arguments);
int plot_cli(const std::vector<std::string>& arguments);

/// Draws `run_directories`' figures into `out` (also what `furrow run --plot` calls).
int plot_runs(const std::vector<std::string>& run_directories, const std::filesystem::path& out,
              bool svg);

}  // namespace furrow::runtime
