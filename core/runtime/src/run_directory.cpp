#include "run_directory.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "furrow/runtime/cli.hpp"

namespace furrow::runtime {

namespace {

namespace fs = std::filesystem;

constexpr int kCreateFlags = O_WRONLY | O_CREAT | O_NOFOLLOW | O_CLOEXEC;

std::string errno_text() {
  return std::strerror(errno);
}

bool write_all(int fd, std::string_view data) noexcept {
  while (!data.empty()) {
    const ssize_t written = ::write(fd, data.data(), data.size());
    if (written < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    data.remove_prefix(static_cast<std::size_t>(written));
  }
  return true;
}

/// Removes a previous run's files; unlink removes a symlink itself, never its target.
bool remove_run_files(const fs::path& directory, RunDirectoryError& error) {
  for (const std::string_view name : kRunFileNames) {
    const fs::path file = directory / name;
    if (::unlink(file.c_str()) != 0 && errno != ENOENT) {
      error = {kExitRuntimeFault,
               file.string() + ": cannot remove the previous run's file: " + errno_text()};
      return false;
    }
  }
  return true;
}

/// Empty or absent: usable as is. Otherwise the caller decides.
enum class PathState { absent, empty_directory, used_directory, symlink, not_a_directory };

PathState path_state(const fs::path& path) {
  std::error_code code;
  const fs::file_status status = fs::symlink_status(path, code);
  if (code || status.type() == fs::file_type::not_found) return PathState::absent;
  if (status.type() == fs::file_type::symlink) return PathState::symlink;
  if (status.type() != fs::file_type::directory) return PathState::not_a_directory;
  return fs::directory_iterator(path, code) == fs::directory_iterator() && !code
             ? PathState::empty_directory
             : PathState::used_directory;
}

/// runs/<stem>, then runs/<stem>-2, -3, ...: the first that is absent or empty.
fs::path first_free_default(const fs::path& path) {
  fs::path candidate = path;
  for (int suffix = 2;; ++suffix) {
    const PathState state = path_state(candidate);
    if (state == PathState::absent || state == PathState::empty_directory) return candidate;
    std::string name = path.string();
    name.append("-").append(std::to_string(suffix));
    candidate = std::move(name);
  }
}

}  // namespace

std::optional<RunDirectory> RunDirectory::prepare(const RunDirectoryRequest& request,
                                                  RunDirectoryError& error) {
  const fs::path path =
      request.is_default && !request.force ? first_free_default(request.path) : request.path;
  const std::string where = path.string() + ": ";
  switch (path_state(path)) {
    case PathState::symlink:
      error = {kExitUsage,
               where + "output directory is a symbolic link; give the directory itself"};
      return std::nullopt;
    case PathState::not_a_directory:
      error = {kExitUsage, where + "output path exists and is not a directory"};
      return std::nullopt;
    case PathState::used_directory:
      if (!request.force) {
        error = {kExitUsage,
                 where +
                     "output directory exists and is not empty (--force replaces a previous "
                     "run's files in it)"};
        return std::nullopt;
      }
      if (!remove_run_files(path, error)) return std::nullopt;
      break;
    case PathState::absent:
    case PathState::empty_directory:
      break;
  }
  std::error_code code;
  fs::create_directories(path, code);
  if (code) {
    error = {kExitRuntimeFault, where + "cannot create output directory: " + code.message()};
    return std::nullopt;
  }
  return RunDirectory(path);
}

Status RunDirectory::create_reserved(std::string_view name, std::uint64_t reserve_bytes) const {
  const fs::path file = path_ / name;
  const int fd = ::open(file.c_str(), kCreateFlags | O_EXCL, 0644);
  if (fd < 0) return Status::error(file.string() + ": cannot create: " + errno_text());
  // KEEP_SIZE: the blocks are ours but the file stays empty, so appends need no new space.
  const int reserved =
      reserve_bytes > 0 ? ::fallocate(fd, FALLOC_FL_KEEP_SIZE, 0, static_cast<off_t>(reserve_bytes))
                        : 0;
  const int reserve_errno = errno;
  ::close(fd);
  if (reserved != 0 && reserve_errno != EOPNOTSUPP) {
    return Status::error(file.string() + ": cannot reserve " + byte_count_text(reserve_bytes) +
                         ": " + std::strerror(reserve_errno));
  }
  return Status::ok();
}

void RunDirectory::discard() const noexcept {
  for (const std::string_view name : kRunFileNames) {
    const std::string file = (path_ / name).string();
    (void)::unlink(file.c_str());
  }
}

std::optional<std::uint64_t> RunDirectory::free_bytes() const {
  struct statvfs info {};
  if (::statvfs(path_.c_str(), &info) != 0) return std::nullopt;
  return static_cast<std::uint64_t>(info.f_bavail) * info.f_frsize;
}

Status write_file_atomically(const fs::path& path, std::string_view content) {
  fs::path temporary = path;
  temporary += ".tmp";
  const int fd = ::open(temporary.c_str(), kCreateFlags, 0644);
  if (fd < 0) return Status::error(temporary.string() + ": cannot create: " + errno_text());
  struct stat info {};
  const bool regular = ::fstat(fd, &info) == 0 && S_ISREG(info.st_mode);
  const bool written = regular && write_all(fd, content) &&
                       ::ftruncate(fd, static_cast<off_t>(content.size())) == 0 && ::fsync(fd) == 0;
  const std::string reason = regular ? errno_text() : "not a regular file";
  ::close(fd);
  if (!written) {
    ::unlink(temporary.c_str());
    return Status::error(temporary.string() + ": cannot write: " + reason);
  }
  if (::rename(temporary.c_str(), path.c_str()) != 0) {
    return Status::error(path.string() + ": cannot write: " + errno_text());
  }
  return Status::ok();
}

std::string byte_count_text(std::uint64_t bytes) {
  static constexpr const char* kUnits[] = {"B", "kB", "MB", "GB", "TB"};
  double value = static_cast<double>(bytes);
  std::size_t unit = 0;
  while (value >= 1000.0 && unit + 1 < std::size(kUnits)) {
    value /= 1000.0;
    ++unit;
  }
  char text[32];
  std::snprintf(text, sizeof text, unit == 0 ? "%.0f %s" : "%.1f %s", value, kUnits[unit]);
  return text;
}

}  // namespace furrow::runtime
