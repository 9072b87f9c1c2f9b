// summary.json and summary.md of a sweep (docs/sweep.md).
#include <cstdio>
#include <fstream>
#include <sstream>

#include "json_text.hpp"
#include "sweep_glance.hpp"
#include "sweep_summary.hpp"

namespace furrow::runtime {

namespace {

std::string cell_keys_json(const CellSummary& cell, const SweepTable& table) {
  std::string json = "{";
  bool first = true;
  for (std::size_t k = 0; k < table.key_columns.size(); ++k) {
    if (cell.first->key_values[k].empty()) continue;
    json += (first ? "" : ", ") + json_string(table.key_columns[k]) + ": " +
            json_string(cell.first->key_values[k]);
    first = false;
  }
  return json + "}";
}

std::string figures_json(const CellSummary& cell) {
  std::string json = "{";
  for (std::size_t i = 0; i < cell.figure_paths.size(); ++i) {
    const FigureStats& f = cell.figures[i];
    json += (i ? ",\n        " : "\n        ") + json_string(cell.figure_paths[i]) + ": ";
    if (f.count == 0) {
      json += "{\"runs\": 0}";
      continue;
    }
    json += "{\"runs\": " + std::to_string(f.count) + ", \"mean\": " + json_number(f.mean) +
            ", \"std\": " + json_number(f.std_dev) + ", \"worst\": " + json_number(f.worst) +
            ", \"worst_seed\": " + std::to_string(f.worst_seed) + "}";
  }
  return json + "}";
}

std::string cell_json(const CellSummary& cell, const SweepTable& table) {
  const SweepRow& row = *cell.first;
  return "    {\"cell\": " + std::to_string(cell.cell) +
         ", \"strategy\": " + json_string(row.strategy) +
         ", \"scenario\": " + json_string(row.scenario) +
         ", \"keys\": " + cell_keys_json(cell, table) +
         ", \"reachable\": " + (row.reachable ? "true" : "false") +
         ", \"runs\": " + std::to_string(cell.runs) +
         ", \"failed\": " + std::to_string(cell.failed) +
         ", \"left_track\": " + std::to_string(cell.left_track) +
         ",\n      \"figures\": " + figures_json(cell) + "}";
}

std::string summary_json(const std::vector<CellSummary>& cells, const SweepTable& table,
                         const std::string& sweep_file) {
  std::size_t failed = 0, left = 0;
  for (const CellSummary& cell : cells) {
    failed += cell.failed;
    left += cell.left_track;
  }
  std::string json = "{\n  \"sweep\": " + json_string(sweep_file) +
                     ",\n  \"runs\": " + std::to_string(table.rows.size()) +
                     ",\n  \"failed\": " + std::to_string(failed) +
                     ",\n  \"left_track\": " + std::to_string(left) + ",\n  \"cells\": [\n";
  for (std::size_t i = 0; i < cells.size(); ++i) {
    json += cell_json(cells[i], table) + (i + 1 < cells.size() ? ",\n" : "\n");
  }
  return json + "  ]\n}\n";
}

/// "mean (worst)" of a figure scaled by `scale`, or "-".
std::string mean_worst(const CellSummary& cell, const std::string& path, double scale,
                       const char* format) {
  const FigureStats* f = cell.figure(path);
  if (f == nullptr) return "-";
  char text[64];
  std::snprintf(text, sizeof text, format, f->mean * scale, f->worst * scale);
  return text;
}

/// "mean (worst) recovery (unrecovered outages)" over the seeds, or "-" for a cell without outages.
std::string recovery_text(const CellSummary& cell) {
  const FigureStats* count = cell.figure("gnss_outages.count");
  if (count == nullptr || count->worst == 0.0) return "-";
  const FigureStats* unrecovered = cell.figure("gnss_outages.unrecovered");
  const FigureStats* recovery = cell.figure("gnss_outages.worst_recovery_s");
  const double runs_unrecovered =
      unrecovered ? unrecovered->mean * static_cast<double>(unrecovered->count) : 0.0;
  char text[64];
  std::snprintf(text, sizeof text, "%s (%.0f)",
                recovery
                    ? mean_worst(cell, "gnss_outages.worst_recovery_s", 1.0, "%.1f (%.1f)").c_str()
                    : "-",
                runs_unrecovered);
  return text;
}

std::string markdown(const std::vector<CellSummary>& cells, const SweepTable& table,
                     const std::string& sweep_file) {
  const std::string as = "tracking.after_start.";
  std::ostringstream md;
  md << "# Sweep " << sweep_file << "\n\n"
     << glance_markdown(cells, table)
     << "## Every cell\n\nAfter the start transient (`run.settle_s`), mean over "
     << "the seeds (worst seed): errors in cm, steering at its stop in % of ticks; GNSS outages "
     << "(`run.gnss_outage_min_s` and longer) and their recoveries are left out of the tracking "
     << "columns and judged by the last: seconds from the fix's return until both bodies are "
     << "back under `run.gnss_recovered_m`, and how many outages did not end in a recovery within "
     << "`run.gnss_recovery_allowance_s`.\n\n"
     << "| strategy | scenario | keys | reachable | runs | failed | left track | tractor "
        "straight | tractor curve | trailer straight | trailer curve | tractor max | trailer max "
        "| steering at stop (tractor / trailer) | GNSS recovery s (unrecovered outages) |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const CellSummary& cell : cells) {
    std::string keys;
    for (std::size_t k = 0; k < table.key_columns.size(); ++k) {
      if (cell.first->key_values[k].empty()) continue;
      keys += (keys.empty() ? "" : ", ") + table.key_columns[k] + "=" + cell.first->key_values[k];
    }
    md << "| " << cell.first->strategy << " | " << cell.first->scenario << " | "
       << (keys.empty() ? "-" : keys) << " | " << (cell.first->reachable ? "yes" : "no") << " | "
       << cell.runs << " | " << cell.failed << " | " << cell.left_track;
    for (const char* figure :
         {"tractor.straight_mean_m", "tractor.curve_mean_m", "trailer.straight_mean_m",
          "trailer.curve_mean_m", "tractor.max_m", "trailer.max_m"}) {
      md << " | " << mean_worst(cell, as + figure, 100.0, "%.1f (%.1f)");
    }
    md << " | "
       << mean_worst(cell, "steering_at_bound.after_start.tractor_share", 100.0, "%.1f (%.1f)")
       << " / "
       << mean_worst(cell, "steering_at_bound.after_start.trailer_share", 100.0, "%.1f (%.1f)")
       << " | " << recovery_text(cell) << " |\n";
  }
  return md.str();
}

Status write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream file(path, std::ios::trunc);
  file << text;
  file.close();
  if (!file) return Status::error(path.string() + ": cannot write");
  return Status::ok();
}

}  // namespace

Status write_sweep_summaries(const std::filesystem::path& directory, const SweepTable& table,
                             const std::string& sweep_file) {
  const std::vector<CellSummary> cells = summarize_cells(table);
  Status written = write_text(directory / "summary.json", summary_json(cells, table, sweep_file));
  if (!written) return written;
  return write_text(directory / "summary.md", markdown(cells, table, sweep_file));
}

}  // namespace furrow::runtime
