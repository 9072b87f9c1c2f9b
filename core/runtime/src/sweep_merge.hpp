#pragma once
// `furrow sweep merge DIR... --out DIR`: joins the shards of one sweep into the result the
// whole sweep writes, row for row; and the writer of a result directory both share.

#include <filesystem>
#include <string>
#include <vector>

#include "sweep_manifest.hpp"
#include "sweep_table.hpp"

namespace furrow::runtime {

/// runs.csv, summary.json, summary.md and shard.toml of `table` into `directory`; an exit code.
int write_sweep_results(const std::filesystem::path& directory, const SweepTable& table,
                        const SweepManifest& manifest);

/// Exit code: 0, 2 (no DIR, shards of different sweeps, runs missing or given twice with
/// different results, unreadable shard) or 6 (cannot write).
int merge_sweeps(const std::vector<std::string>& directories,
                 const std::filesystem::path& output_directory);

}  // namespace furrow::runtime
