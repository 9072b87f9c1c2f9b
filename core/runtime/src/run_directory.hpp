#pragma once
// The output directory of one run: made fresh before the first command, its files created by
// this process only (never through a symlink), space for the log and the summary claimed up
// front, completion marked by summary.json appearing whole (written last, by rename).

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "furrow/runtime/status.hpp"

namespace furrow::runtime {

/// The files a run writes; `--force` removes exactly these, summary.json first.
inline constexpr std::string_view kRunFileNames[] = {
    "summary.json", "summary.json.tmp", "log.csv", "events.csv", "config.toml", "config.toml.tmp"};

struct RunDirectoryRequest {
  std::filesystem::path path;
  /// True when the path was not given (runs/<config stem>): a used one is not an error, the
  /// run takes the first free sibling "<path>-2", "<path>-3", ...
  bool is_default = false;
  bool force = false;  ///< An existing run's files may be replaced.
};

struct RunDirectoryError {
  int exit_code = 0;
  std::string message;
};

class RunDirectory {
 public:
  /// Refuses a symlink, a non-directory or (without force) a non-empty directory; with force,
  /// removes the previous run's files; creates the directory.
  static std::optional<RunDirectory> prepare(const RunDirectoryRequest& request,
                                             RunDirectoryError& error);

  const std::filesystem::path& path() const noexcept { return path_; }
  std::filesystem::path file(std::string_view name) const { return path_ / name; }

  /// Creates an empty file (exclusive, no symlink followed) and claims `reserve_bytes` of disk
  /// for it without changing its size, so a full disk shows before the first command.
  Status create_reserved(std::string_view name, std::uint64_t reserve_bytes) const;

  /// Removes the run's files again (a run that never started leaves an empty directory).
  void discard() const noexcept;

  /// Free bytes on the directory's file system.
  std::optional<std::uint64_t> free_bytes() const;

 private:
  explicit RunDirectory(std::filesystem::path path) : path_(std::move(path)) {}
  std::filesystem::path path_;
};

/// Writes `content` to `path` whole or not at all: into "<path>.tmp" (created here or reserved
/// by create_reserved, never followed through a symlink), flushed to disk, then renamed.
Status write_file_atomically(const std::filesystem::path& path, std::string_view content);

/// "1.2 GB", "340 kB": a byte count for messages.
std::string byte_count_text(std::uint64_t bytes);

}  // namespace furrow::runtime
