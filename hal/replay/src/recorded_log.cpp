#include "furrow/replay/recorded_log.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

namespace furrow::replay {

using runtime::Status;

/// Splits the file into lines and fields and checks them; one instance per read.
class RecordedLogParser {
 public:
  RecordedLogParser(const std::filesystem::path& path, std::span<const std::string_view> numeric,
                    RecordedLog& log)
      : name_(path.string()), numeric_(numeric), log_(log) {}

  Status parse(const std::string& text);

 private:
  Status fail(std::size_t line, std::size_t column, const std::string& message) const {
    std::ostringstream out;
    out << name_ << ":" << line;
    if (column > 0) out << ":" << column;
    out << ": " << message;
    return Status::error(out.str());
  }
  static std::vector<std::string_view> split(std::string_view line);
  Status parse_header(std::string_view line);
  Status parse_row(std::string_view line, std::size_t line_number);
  Status parse_field(std::string_view field, std::size_t line_number, std::size_t char_column,
                     std::size_t column);

  std::string name_;
  std::span<const std::string_view> numeric_;
  RecordedLog& log_;
  std::vector<bool> must_be_numeric_;
};

std::vector<std::string_view> RecordedLogParser::split(std::string_view line) {
  std::vector<std::string_view> fields;
  while (true) {
    const std::size_t comma = line.find(',');
    fields.push_back(line.substr(0, comma));
    if (comma == std::string_view::npos) return fields;
    line.remove_prefix(comma + 1);
  }
}

Status RecordedLogParser::parse_header(std::string_view line) {
  for (std::string_view name : split(line)) log_.columns_.emplace_back(name);
  for (std::string_view wanted : numeric_) {
    if (!log_.has(wanted)) {
      return fail(1, 0,
                  "missing column '" + std::string(wanted) +
                      "' (header: " + std::to_string(log_.columns_.size()) + " columns)");
    }
  }
  log_.time_column_ = log_.index_of("t");
  if (log_.time_column_ == RecordedLog::npos) return fail(1, 0, "missing column 't'");
  must_be_numeric_.assign(log_.columns_.size(), false);
  for (std::string_view wanted : numeric_) must_be_numeric_[log_.index_of(wanted)] = true;
  must_be_numeric_[log_.time_column_] = true;
  return Status::ok();
}

Status RecordedLogParser::parse_field(std::string_view field, std::size_t line_number,
                                      std::size_t char_column, std::size_t column) {
  double value = std::nan("");
  if (!field.empty()) {
    const auto [end, error] = std::from_chars(field.data(), field.data() + field.size(), value);
    const bool number = error == std::errc{} && end == field.data() + field.size();
    if (!number || !std::isfinite(value)) {
      if (must_be_numeric_[column]) {
        return fail(
            line_number, char_column,
            log_.columns_[column] + ": '" + std::string(field) + "' is not a finite number");
      }
      value = std::nan("");  // A text column (segment) or a diagnostic replay does not read.
    }
  }
  log_.values_.push_back(value);
  return Status::ok();
}

Status RecordedLogParser::parse_row(std::string_view line, std::size_t line_number) {
  const std::vector<std::string_view> fields = split(line);
  if (fields.size() != log_.columns_.size()) {
    return fail(line_number, 0,
                "expected " + std::to_string(log_.columns_.size()) +
                    " fields as in the header, got " + std::to_string(fields.size()));
  }
  std::size_t char_column = 1;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (Status status = parse_field(fields[i], line_number, char_column, i); !status) {
      return status;
    }
    char_column += fields[i].size() + 1;
  }
  const std::size_t row = log_.rows_++;
  const double t = log_.time_s(row);
  if (std::isnan(t)) return fail(line_number, 1, "t: empty (every row needs its time)");
  if (row > 0 && !(t > log_.time_s(row - 1))) {
    return fail(line_number, 1,
                "t: " + std::string(fields[log_.time_column_]) +
                    " does not follow the previous row's time");
  }
  return Status::ok();
}

Status RecordedLogParser::parse(const std::string& text) {
  if (text.empty()) return fail(1, 0, "empty file (expected a log.csv header)");
  std::size_t line_number = 0;
  std::size_t start = 0;
  while (start < text.size()) {
    ++line_number;
    const std::size_t end = text.find('\n', start);
    if (end == std::string::npos) {
      return fail(line_number, 0, "last line has no newline: the log is truncated");
    }
    const std::string_view line(text.data() + start, end - start);
    Status status = line_number == 1 ? parse_header(line) : parse_row(line, line_number);
    if (!status) return status;
    start = end + 1;
  }
  if (log_.rows_ == 0) return fail(line_number, 0, "no rows after the header");
  return Status::ok();
}

Status RecordedLog::read(const std::filesystem::path& path,
                         std::span<const std::string_view> numeric_columns, RecordedLog& log) {
  log = RecordedLog{};
  std::ifstream file(path, std::ios::binary);
  if (!file) return Status::error(path.string() + ": cannot open the recorded log");
  std::ostringstream content;
  content << file.rdbuf();
  RecordedLogParser parser(path, numeric_columns, log);
  Status status = parser.parse(content.str());
  if (!status) log = RecordedLog{};
  return status;
}

std::size_t RecordedLog::index_of(std::string_view column) const noexcept {
  const auto found = std::find(columns_.begin(), columns_.end(), column);
  return found == columns_.end() ? npos : static_cast<std::size_t>(found - columns_.begin());
}

std::size_t RecordedLog::row_at(double time_s, std::size_t from) const noexcept {
  constexpr double kTimeTolerance_s = 1e-9;
  if (rows_ == 0 || time_s + kTimeTolerance_s < this->time_s(0)) return npos;
  std::size_t row = std::min(from, rows_ - 1);
  if (this->time_s(row) > time_s + kTimeTolerance_s) row = 0;  // Time went back: search again.
  while (row + 1 < rows_ && this->time_s(row + 1) <= time_s + kTimeTolerance_s) ++row;
  return row;
}

}  // namespace furrow::replay
