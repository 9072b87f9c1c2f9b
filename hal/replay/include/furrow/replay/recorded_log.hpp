#pragma once
// A recorded log.csv (docs/outputs.md) held in memory for replay: read and checked once at
// setup, then looked up by time on the tick path without allocating.

#include <cstddef>
#include <filesystem>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "furrow/runtime/status.hpp"

namespace furrow::replay {

class RecordedLog {
 public:
  static constexpr std::size_t npos = std::numeric_limits<std::size_t>::max();

  /// Reads `path`. Every column named in `numeric_columns` must be present, and each of its
  /// fields empty (no value, NaN) or a finite number; `t` must be present and strictly
  /// increasing. Other columns are kept as numbers where they parse, NaN elsewhere. Errors
  /// name the file, line and column: "log.csv:12:31: meas_xt: 'abc' is not a number".
  static runtime::Status read(const std::filesystem::path& path,
                              std::span<const std::string_view> numeric_columns, RecordedLog& log);

  std::size_t rows() const noexcept { return rows_; }
  std::size_t index_of(std::string_view column) const noexcept;
  bool has(std::string_view column) const noexcept { return index_of(column) != npos; }
  /// The value at (row, column index); NaN for an empty field.
  double at(std::size_t row, std::size_t column) const noexcept {
    return values_[row * columns_.size() + column];
  }
  double time_s(std::size_t row) const noexcept { return at(row, time_column_); }
  /// The 1-based line of `row` in the file (the header is line 1).
  std::size_t line_of(std::size_t row) const noexcept { return row + 2; }

  /// The last row recorded at or before `time_s` (within 1 ns, so tick times computed as
  /// k x period match the recorded ones), searching forward from `from`; npos when `time_s`
  /// precedes the first row.
  std::size_t row_at(double time_s, std::size_t from) const noexcept;

 private:
  std::vector<std::string> columns_;
  std::vector<double> values_;  ///< Row-major, rows_ x columns_.size().
  std::size_t rows_ = 0;
  std::size_t time_column_ = 0;
  friend class RecordedLogParser;
};

}  // namespace furrow::replay
