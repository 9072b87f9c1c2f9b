#include "furrow/runtime/csv_log_writer.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <set>

namespace furrow::runtime {

namespace {
// Shortest round-trip text of a double is at most 24 characters; text cells get a fixed cap.
constexpr std::size_t kNumberWidth = 32;
constexpr std::size_t kTextWidth = 32;
constexpr std::size_t kMessageWidth = 240;

std::size_t width_of(ColumnKind kind) noexcept {
  // A message may double every character and adds two quotes.
  return kind == ColumnKind::message ? 2 * kMessageWidth + 2 : kNumberWidth;
}

/// Writes `text` quoted as one CSV field; returns the end.
char* write_message(char* cursor, std::string_view text) noexcept {
  *cursor++ = '"';
  for (const char c : text.substr(0, kMessageWidth)) {
    if (c == '"') *cursor++ = '"';
    *cursor++ = (c == '\n' || c == '\r') ? ' ' : c;
  }
  *cursor++ = '"';
  return cursor;
}

bool write_all(int fd, const char* data, std::size_t size) noexcept {
  while (size > 0) {
    const ssize_t written = ::write(fd, data, size);
    if (written < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    data += written;
    size -= static_cast<std::size_t>(written);
  }
  return true;
}
}  // namespace

CsvLogWriter::~CsvLogWriter() {
  if (fd_ >= 0) ::close(fd_);
}

Status CsvLogWriter::open(const std::filesystem::path& path, std::vector<LogColumn> columns) {
  std::set<std::string> seen;
  for (const auto& column : columns) {
    if (!seen.insert(column.name).second) {
      return Status::error("log column '" + column.name + "' is defined twice");
    }
  }
  // No O_TRUNC: truncating would give back a reservation made for the empty file.
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    return Status::error(path.string() + ": cannot create log file: " + std::strerror(errno));
  }
  struct stat info {};
  if (::fstat(fd_, &info) != 0 || !S_ISREG(info.st_mode)) {
    return Status::error(path.string() + ": cannot create log file: not a regular file");
  }
  if (info.st_size > 0 && ::ftruncate(fd_, 0) != 0) {
    return Status::error(path.string() + ": cannot empty log file: " + std::strerror(errno));
  }
  columns_ = std::move(columns);
  values_.assign(columns_.size(), std::numeric_limits<double>::quiet_NaN());
  texts_.assign(columns_.size(), std::string_view{});
  std::size_t row_size = 2;
  for (const auto& column : columns_) row_size += width_of(column.kind) + 1;
  buffer_.resize(row_size);

  std::string header;
  for (std::size_t i = 0; i < columns_.size(); ++i) {
    header += (i ? "," : "") + columns_[i].name;
  }
  header += '\n';
  if (!write_all(fd_, header.data(), header.size())) {
    const int error = errno;
    (void)::ftruncate(fd_, 0);
    return Status::error(path.string() + ": cannot write log header: " + std::strerror(error));
  }
  complete_bytes_ = static_cast<std::int64_t>(header.size());
  return Status::ok();
}

std::size_t CsvLogWriter::index_of(std::string_view name) const noexcept {
  for (std::size_t i = 0; i < columns_.size(); ++i) {
    if (columns_[i].name == name) return i;
  }
  return npos;
}

bool CsvLogWriter::commit() noexcept {
  if (fd_ < 0) return false;
  char* cursor = buffer_.data();
  for (std::size_t i = 0; i < columns_.size(); ++i) {
    if (i) *cursor++ = ',';
    switch (columns_[i].kind) {
      case ColumnKind::text: {
        const std::size_t size = std::min(texts_[i].size(), kTextWidth);
        // An empty text may have no storage at all: memcpy from null is undefined even for 0.
        if (size != 0) std::memcpy(cursor, texts_[i].data(), size);
        cursor += size;
        break;
      }
      case ColumnKind::message:
        cursor = write_message(cursor, texts_[i]);
        break;
      case ColumnKind::integer:
        if (std::isfinite(values_[i])) {
          cursor = std::to_chars(cursor, cursor + kNumberWidth,
                                 static_cast<long long>(std::llround(values_[i])))
                       .ptr;
        }
        break;
      case ColumnKind::real:
        if (std::isfinite(values_[i])) {
          cursor = std::to_chars(cursor, cursor + kNumberWidth, values_[i]).ptr;
        }
        break;
    }
    values_[i] = std::numeric_limits<double>::quiet_NaN();
    texts_[i] = {};
  }
  *cursor++ = '\n';
  const auto size = static_cast<std::size_t>(cursor - buffer_.data());
  if (!write_all(fd_, buffer_.data(), size)) {
    // Whatever part of the row reached the file is cut off again; the offset goes back with it.
    if (::ftruncate(fd_, complete_bytes_) == 0) (void)::lseek(fd_, complete_bytes_, SEEK_SET);
    return false;
  }
  complete_bytes_ += static_cast<std::int64_t>(size);
  return true;
}

}  // namespace furrow::runtime
