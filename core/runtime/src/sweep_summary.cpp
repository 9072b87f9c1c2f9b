#include "sweep_summary.hpp"

#include <cmath>
#include <fstream>
#include <map>

#include "json_text.hpp"

namespace furrow::runtime {

namespace {

bool starts_with(const std::string& text, const std::string& prefix) {
  return text.rfind(prefix, 0) == 0;
}

bool ends_with(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

FigureStats figure_stats(const std::vector<const SweepRow*>& rows, const std::string& path) {
  FigureStats stats;
  double sum = 0.0, sum_squares = 0.0;
  for (const SweepRow* row : rows) {
    const std::string* text = row->leaf(path);
    if (row->exit_status != 0 || text == nullptr) continue;
    const double value = std::strtod(text->c_str(), nullptr);
    if (stats.count == 0 || value > stats.worst) {
      stats.worst = value;
      stats.worst_seed = row->seed;
    }
    ++stats.count;
    sum += value;
    sum_squares += value * value;
  }
  if (stats.count == 0) return stats;
  const double n = static_cast<double>(stats.count);
  stats.mean = sum / n;
  if (stats.count > 1) {
    stats.std_dev = std::sqrt(std::max(0.0, (sum_squares - n * stats.mean * stats.mean) / (n - 1)));
  }
  return stats;
}

CellSummary summarize_cell(const std::vector<const SweepRow*>& rows) {
  CellSummary summary;
  summary.cell = rows.front()->cell;
  summary.first = rows.front();
  summary.runs = rows.size();
  for (const SweepRow* row : rows) {
    if (row->exit_status != 0) ++summary.failed;
    const std::string* left = row->leaf("left_track.left");
    if (left && *left == "1") ++summary.left_track;
    for (const JsonLeaf& leaf : row->leaves) {
      if (!is_cell_figure(leaf.path)) continue;
      bool known = false;
      for (const std::string& path : summary.figure_paths) known = known || path == leaf.path;
      if (!known) summary.figure_paths.push_back(leaf.path);
    }
  }
  for (const std::string& path : summary.figure_paths) {
    summary.figures.push_back(figure_stats(rows, path));
  }
  return summary;
}

}  // namespace

const FigureStats* CellSummary::figure(const std::string& path) const {
  for (std::size_t i = 0; i < figure_paths.size(); ++i) {
    if (figure_paths[i] == path) return figures[i].count ? &figures[i] : nullptr;
  }
  return nullptr;
}

bool is_cell_figure(const std::string& path) {
  for (const char* prefix :
       {"tracking.", "estimation.", "steering_at_bound.", "timing_us.", "gnss_outages."}) {
    if (!starts_with(path, prefix)) continue;
    // Counts and settings are the same for every seed: not figures.
    for (const char* setting : {".samples", ".ticks", "settle_s", "_limit_rad", ".min_s",
                                ".allowance_s", ".recovered_m", ".hold_s"}) {
      if (ends_with(path, setting)) return false;
    }
    return true;
  }
  return path == "fallbacks" || path == "deadline_misses" || path == "overruns";
}

std::vector<CellSummary> summarize_cells(const SweepTable& table) {
  std::map<std::size_t, std::vector<const SweepRow*>> by_cell;
  for (const SweepRow& row : table.rows) by_cell[row.cell].push_back(&row);
  std::vector<CellSummary> cells;
  for (const auto& [cell, rows] : by_cell) cells.push_back(summarize_cell(rows));
  return cells;
}

}  // namespace furrow::runtime
