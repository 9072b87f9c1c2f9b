#pragma once
// DIR/shard.toml: which sweep a result directory holds and which of its runs, so that
// `furrow sweep merge` only joins shards of the same sweep and notices a missing one.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "furrow/runtime/status.hpp"

namespace furrow::runtime {

struct SweepManifest {
  std::string sweep_file;
  std::uint64_t fingerprint = 0;  ///< SweepPlan::fingerprint.
  std::size_t runs_total = 0;     ///< Runs of the whole sweep.
  std::size_t shard = 1;          ///< 1-based.
  std::size_t shards = 1;
};

Status write_manifest(const std::filesystem::path& directory, const SweepManifest& manifest);
/// Reads DIR/shard.toml with the config loader; `error` names the file, line and key.
std::optional<SweepManifest> read_manifest(const std::filesystem::path& directory,
                                           std::string& error);

}  // namespace furrow::runtime
