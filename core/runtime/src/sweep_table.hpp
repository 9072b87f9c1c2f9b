#pragma once
// A sweep's rows, one per run (the cell's keys, the seed, the exit status and every numeric
// leaf of the run's summary.json), and runs.csv, which holds them: written by `furrow sweep`,
// read back by `furrow sweep merge` (docs/sweep.md).

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "furrow/runtime/status.hpp"
#include "json_text.hpp"

namespace furrow::runtime {

struct SweepRow {
  std::size_t run = 0;
  std::size_t cell = 0;
  std::string strategy;
  std::string scenario;
  std::vector<std::string> key_values;  ///< Aligned with SweepTable::key_columns.
  std::uint64_t seed = 0;
  int exit_status = 0;  ///< The run's exit code; 128 + the signal that killed it.
  bool reachable = true;
  std::vector<JsonLeaf> leaves;  ///< summary.json's numeric leaves; empty without a summary.

  /// The leaf's text, or nullptr when the row has none (or it is null).
  const std::string* leaf(const std::string& path) const;
};

struct SweepTable {
  std::vector<std::string> key_columns;
  std::vector<SweepRow> rows;  ///< In run order.
};

/// Writes runs.csv: run, cell, strategy, scenario, the key columns, seed, exit_status,
/// reachable, then every leaf path in first-use order over the rows.
Status write_runs_csv(const std::filesystem::path& path, const SweepTable& table);

/// Reads a runs.csv written by write_runs_csv; `error` says what is wrong when nullopt.
std::optional<SweepTable> read_runs_csv(const std::filesystem::path& path, std::string& error);

}  // namespace furrow::runtime
