#include "sweep_glance.hpp"

#include <cstdio>
#include <map>
#include <sstream>

namespace furrow::runtime {

namespace {

/// A row of the table: a scenario and its keys, whatever the strategy.
std::string row_name(const CellSummary& cell, const SweepTable& table) {
  std::string keys;
  for (std::size_t k = 0; k < table.key_columns.size(); ++k) {
    if (cell.first->key_values[k].empty()) continue;
    keys += (keys.empty() ? "" : ", ") + table.key_columns[k] + "=" + cell.first->key_values[k];
  }
  return cell.first->scenario + " | " + (keys.empty() ? "-" : keys);
}

double figure_mean(const CellSummary& cell, const std::string& path) {
  const FigureStats* f = cell.figure(path);
  return f ? f->mean : -1.0;
}

/// "mean (max)" of the tractor after the start in cm, bold for the row's best strategy, and
/// the runs that left the track or failed.
std::string entry(const CellSummary& cell, bool best) {
  const FigureStats* mean = cell.figure("tracking.after_start.tractor.mean_m");
  const FigureStats* max = cell.figure("tracking.after_start.tractor.max_m");
  if (mean == nullptr || max == nullptr) return "-";
  char text[96];
  std::snprintf(text, sizeof text, best ? "**%.1f** (%.0f)" : "%.1f (%.0f)", mean->mean * 100.0,
                max->worst * 100.0);
  std::string out = text;
  if (cell.left_track)
    out += " left " + std::to_string(cell.left_track) + "/" + std::to_string(cell.runs);
  if (cell.failed) out += " failed " + std::to_string(cell.failed);
  return out;
}

}  // namespace

std::string glance_markdown(const std::vector<CellSummary>& cells, const SweepTable& table) {
  std::vector<std::string> strategies, rows;
  std::map<std::string, std::map<std::string, const CellSummary*>> grid;  // row -> strategy
  std::map<std::string, bool> reachable;
  for (const CellSummary& cell : cells) {
    const std::string& strategy = cell.first->strategy;
    const std::string row = row_name(cell, table);
    if (grid.find(row) == grid.end()) rows.push_back(row);
    bool known = false;
    for (const std::string& s : strategies) known = known || s == strategy;
    if (!known) strategies.push_back(strategy);
    grid[row][strategy] = &cell;
    reachable[row] = cell.first->reachable;
  }
  std::ostringstream md;
  md << "## At a glance\n\nTractor error after the start transient, in cm: mean over the seeds "
        "(worst seed's max); the best strategy of each row in bold; runs that left the track "
        "(`run.left_track_m`) or failed.\n\n| scenario | keys | reachable |";
  for (const std::string& s : strategies) md << " " << s << " |";
  md << "\n|---|---|---|";
  for (std::size_t i = 0; i < strategies.size(); ++i) md << "---|";
  md << "\n";
  for (const std::string& row : rows) {
    const CellSummary* best = nullptr;
    for (const auto& [strategy, cell] : grid[row]) {
      const double mean = figure_mean(*cell, "tracking.after_start.tractor.mean_m");
      if (mean >= 0.0 &&
          (best == nullptr || mean < figure_mean(*best, "tracking.after_start.tractor.mean_m")))
        best = cell;
    }
    md << "| " << row << " | " << (reachable[row] ? "yes" : "no") << " |";
    for (const std::string& s : strategies) {
      const auto found = grid[row].find(s);
      md << " " << (found == grid[row].end() ? "-" : entry(*found->second, found->second == best))
         << " |";
    }
    md << "\n";
  }
  return md.str() + "\n";
}

}  // namespace furrow::runtime
