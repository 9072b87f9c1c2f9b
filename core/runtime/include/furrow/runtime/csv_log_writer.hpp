#pragma once
// One CSV row per tick, written with a single write(2) each, so a run killed at any moment
// leaves a file whose every complete line is a valid row; a row the disk could only take in
// part is cut off again, so a full disk leaves no partial line either. Formatting uses a
// buffer sized at open(); commit() never allocates.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "furrow/runtime/status.hpp"

namespace furrow::runtime {

/// text: a short name (up to 32 characters, written as is); message: free text up to 240
/// characters, written quoted with inner quotes doubled and line breaks as spaces.
enum class ColumnKind { real, integer, text, message };

struct LogColumn {
  std::string name;
  ColumnKind kind = ColumnKind::real;
};

class CsvLogWriter {
 public:
  CsvLogWriter() = default;
  CsvLogWriter(const CsvLogWriter&) = delete;
  CsvLogWriter& operator=(const CsvLogWriter&) = delete;
  ~CsvLogWriter();

  /// Creates (or empties) the file and writes the header; never follows a symlink at `path`,
  /// and keeps disk space reserved for an empty file (RunDirectory::create_reserved). Column
  /// names must be unique.
  Status open(const std::filesystem::path& path, std::vector<LogColumn> columns);

  std::size_t column_count() const noexcept { return columns_.size(); }
  /// Index of a column by name, or npos.
  std::size_t index_of(std::string_view name) const noexcept;
  static constexpr std::size_t npos = static_cast<std::size_t>(-1);

  /// Values of the row being built; NaN is written as an empty field (missing).
  void set(std::size_t column, double value) noexcept { values_[column] = value; }
  /// Text cells must point to storage that lives until commit() (string literals).
  void set_text(std::size_t column, std::string_view text) noexcept { texts_[column] = text; }

  /// Formats and writes the row, then clears it. Returns false if the write failed; the file
  /// then ends with the last complete row.
  bool commit() noexcept;

 private:
  std::vector<LogColumn> columns_;
  std::vector<double> values_;
  std::vector<std::string_view> texts_;
  std::vector<char> buffer_;
  int fd_ = -1;
  std::int64_t complete_bytes_ = 0;  ///< File size after the last complete row.
};

}  // namespace furrow::runtime
