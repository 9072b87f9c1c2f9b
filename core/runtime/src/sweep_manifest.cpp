#include "sweep_manifest.hpp"

#include <cinttypes>
#include <cstdio>
#include <fstream>

#include "config_node.hpp"
#include "config_text.hpp"
#include "furrow/runtime/config.hpp"

namespace furrow::runtime {

Status write_manifest(const std::filesystem::path& directory, const SweepManifest& manifest) {
  char fingerprint[32];
  std::snprintf(fingerprint, sizeof fingerprint, "%016" PRIx64, manifest.fingerprint);
  std::ofstream file(directory / "shard.toml", std::ios::trunc);
  file << "# Written by furrow sweep: the sweep and the share of its runs in this directory.\n"
       << "sweep = " << config_detail::quoted(manifest.sweep_file) << "\n"
       << "fingerprint = \"" << fingerprint << "\"\n"
       << "runs_total = " << manifest.runs_total << "\n"
       << "shard = " << manifest.shard << "\n"
       << "shards = " << manifest.shards << "\n";
  file.close();
  if (!file) return Status::error((directory / "shard.toml").string() + ": cannot write");
  return Status::ok();
}

std::optional<SweepManifest> read_manifest(const std::filesystem::path& directory,
                                           std::string& error) {
  const std::filesystem::path path = directory / "shard.toml";
  const ConfigLoadResult loaded = ConfigDocument::load(path);
  if (!loaded.document) {
    error = loaded.errors.front().to_string();
    return std::nullopt;
  }
  const config_detail::ConfigNode& root = loaded.document->tree();
  SweepManifest manifest;
  auto text = [&](const char* key) -> const config_detail::ConfigNode* {
    const config_detail::ConfigNode* node = root.find(key);
    if (node == nullptr) error = path.string() + ": " + key + ": missing";
    return node;
  };
  const auto* sweep = text("sweep");
  const auto* fingerprint = text("fingerprint");
  const auto* total = text("runs_total");
  const auto* shard = text("shard");
  const auto* shards = text("shards");
  if (!sweep || !fingerprint || !total || !shard || !shards) return std::nullopt;
  manifest.sweep_file = sweep->string_value;
  manifest.fingerprint = std::strtoull(fingerprint->string_value.c_str(), nullptr, 16);
  manifest.runs_total = static_cast<std::size_t>(total->integer_value);
  manifest.shard = static_cast<std::size_t>(shard->integer_value);
  manifest.shards = static_cast<std::size_t>(shards->integer_value);
  return manifest;
}

}  // namespace furrow::runtime
