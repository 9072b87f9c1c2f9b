#include "sweep_merge.hpp"

#include <algorithm>
#include <iostream>
#include <map>

#include "furrow/runtime/cli.hpp"

namespace furrow::runtime {

namespace {

bool same_row(const SweepRow& a, const SweepRow& b) {
  if (a.cell != b.cell || a.seed != b.seed || a.exit_status != b.exit_status ||
      a.leaves.size() != b.leaves.size()) {
    return false;
  }
  for (std::size_t i = 0; i < a.leaves.size(); ++i) {
    if (a.leaves[i].path != b.leaves[i].path || a.leaves[i].text != b.leaves[i].text) return false;
  }
  return true;
}

int merge_error(const std::string& message) {
  std::cerr << "furrow: sweep merge: " << message << "\n";
  return kExitUsage;
}

}  // namespace

int merge_sweeps(const std::vector<std::string>& directories,
                 const std::filesystem::path& output_directory) {
  if (directories.empty()) return merge_error("needs at least one DIR");
  if (output_directory.empty()) return merge_error("needs --out DIR");
  std::optional<SweepManifest> whole;
  SweepTable merged;
  std::map<std::size_t, SweepRow> rows;
  for (const std::string& directory : directories) {
    std::string error;
    const auto manifest = read_manifest(directory, error);
    if (!manifest) return merge_error(error);
    auto table = read_runs_csv(std::filesystem::path(directory) / "runs.csv", error);
    if (!table) return merge_error(error);
    if (!whole) {
      whole = manifest;
      merged.key_columns = table->key_columns;
    } else if (manifest->fingerprint != whole->fingerprint ||
               table->key_columns != merged.key_columns) {
      return merge_error(directory + " holds runs of another sweep than " + directories.front() +
                         " (" + manifest->sweep_file + " against " + whole->sweep_file + ")");
    }
    for (SweepRow& row : table->rows) {
      const auto [at, inserted] = rows.emplace(row.run, row);
      if (!inserted && !same_row(at->second, row)) {
        return merge_error("run " + std::to_string(row.run) +
                           " is in two shards with different "
                           "results (" +
                           directory + ")");
      }
    }
  }
  if (rows.size() != whole->runs_total) {
    return merge_error(std::to_string(whole->runs_total - rows.size()) + " of " +
                       std::to_string(whole->runs_total) + " runs of " + whole->sweep_file +
                       " are in none of the directories (a shard missing?)");
  }
  for (auto& [index, row] : rows) merged.rows.push_back(std::move(row));
  SweepManifest manifest = *whole;
  manifest.shard = 1;
  manifest.shards = 1;
  const int written = write_sweep_results(output_directory, merged, manifest);
  if (written == kExitOk) {
    std::cout << "furrow sweep merge: " << merged.rows.size() << " runs from " << directories.size()
              << " directories into " << output_directory.string() << "\n";
  }
  return written;
}

}  // namespace furrow::runtime
