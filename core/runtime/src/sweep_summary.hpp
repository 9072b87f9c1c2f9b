#pragma once
// Per-cell statistics of a sweep's rows: summary.json (mean, standard deviation and worst seed
// of every tracking, estimation, steering and timing figure; runs failed, runs that left the
// track, reachability) and summary.md, the table docs/sweep.md shows.

#include <filesystem>
#include <string>
#include <vector>

#include "furrow/runtime/status.hpp"
#include "sweep_table.hpp"

namespace furrow::runtime {

/// One figure over a cell's completed runs (exit status 0 and a value).
struct FigureStats {
  std::size_t count = 0;
  double mean = 0.0;
  double std_dev = 0.0;  ///< Sample standard deviation; 0 for one run.
  double worst = 0.0;    ///< The largest value: every figure counted is "more is worse".
  std::uint64_t worst_seed = 0;
};

struct CellSummary {
  std::size_t cell = 0;
  const SweepRow* first = nullptr;  ///< The cell's keys are read from its first row.
  std::size_t runs = 0, failed = 0, left_track = 0;
  std::vector<std::string> figure_paths;
  std::vector<FigureStats> figures;  ///< Aligned with figure_paths.

  const FigureStats* figure(const std::string& path) const;
};

/// Whether summary.json's leaf is one the per-cell statistics cover.
bool is_cell_figure(const std::string& path);

std::vector<CellSummary> summarize_cells(const SweepTable& table);

/// Writes DIR/summary.json and DIR/summary.md; `sweep_file` names the sweep in both.
Status write_sweep_summaries(const std::filesystem::path& directory, const SweepTable& table,
                             const std::string& sweep_file);

}  // namespace furrow::runtime
