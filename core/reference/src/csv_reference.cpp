#include "furrow/reference/csv_reference.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <numbers>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>

#include "furrow/text/text_format.hpp"

namespace furrow::reference {
namespace {

// Column order of the written file; the loader accepts any order.
constexpr std::array<std::string_view, 9> kColumns = {"t",  "xt",   "yt", "psit",   "xi",
                                                      "yi", "psii", "v",  "segment"};
constexpr int kTimeColumn = 0;
constexpr int kSegmentColumn = 8;
// Columns 1..7 hold the state in the model's layout.
static_assert(model::kStateSize == 7);

constexpr std::string_view kExpectedHeader = "t,xt,yt,psit,xi,yi,psii,v,segment";

// Writer: times rounded to 1 ns keep the decimal form short (0.07, not 0.07000000000000001).
constexpr double kTimeQuantumS = 1e-9;
constexpr double kMinPeriodS = 1e-6;
constexpr double kMaxRows = 1e7;
// Beyond these the reference is a typo, not a field: times (s), positions (m), angles (rad)
// within 1e7 (UTM northings fit), speeds within 100 m/s.
constexpr double kMaxMagnitude = 1e7;
constexpr double kMaxSpeedMps = 100.0;

struct Field {
  std::string_view text;  ///< Trimmed.
  int column = 1;         ///< 1-based character column of the trimmed text in its line.
};

bool is_space(char c) {
  return c == ' ' || c == '\t';
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

std::vector<Field> split(std::string_view line) {
  std::vector<Field> fields;
  std::size_t begin = 0;
  while (true) {
    const std::size_t end = std::min(line.find(',', begin), line.size());
    std::string_view raw = line.substr(begin, end - begin);
    std::size_t lead = 0;
    while (lead < raw.size() && is_space(raw[lead])) ++lead;
    fields.push_back({trim(raw), static_cast<int>(begin + lead) + 1});
    if (end == line.size()) break;
    begin = end + 1;
  }
  return fields;
}

std::optional<double> parse_number(std::string_view text) {
  if (text.size() > 1 && text.front() == '+' && text[1] != '-') text.remove_prefix(1);
  double value = 0.0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || text.empty()) {
    return std::nullopt;
  }
  return value;
}

std::string quoted(std::string_view cell) {
  return text::quoted(cell, text::QuoteStyle::single);
}

std::string shortest(double value) {
  return text::number_text(value);
}

}  // namespace

Result<CsvReference> CsvReference::load(const std::filesystem::path& path) {
  using R = Result<CsvReference>;
  const std::string file = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) return R::failure(file + ": cannot open for reading");

  auto at_line = [&file](int line) { return file + ":" + std::to_string(line) + ": "; };
  auto at_cell = [&file](int line, int column) {
    return file + ":" + std::to_string(line) + ":" + std::to_string(column) + ": ";
  };

  CsvReference reference;
  std::array<int, kColumns.size()> field_of_column{};  // header position of each column
  field_of_column.fill(-1);
  std::size_t field_count = 0;
  int header_line = 0;
  int previous_time_line = 0;
  std::string previous_time_text;

  std::string buffer;
  int line_number = 0;
  while (std::getline(in, buffer)) {
    ++line_number;
    std::string_view line = buffer;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    const std::string_view content = trim(line);
    if (content.empty() || content.front() == '#') continue;
    const std::vector<Field> fields = split(line);

    if (header_line == 0) {
      header_line = line_number;
      field_count = fields.size();
      for (std::size_t f = 0; f < fields.size(); ++f) {
        const auto known = std::find(kColumns.begin(), kColumns.end(), fields[f].text);
        if (known == kColumns.end()) {
          return R::failure(at_cell(line_number, fields[f].column) + "unknown column " +
                            quoted(fields[f].text) + " (expected " + std::string(kExpectedHeader) +
                            ")");
        }
        int& slot = field_of_column[known - kColumns.begin()];
        if (slot >= 0) {
          return R::failure(at_cell(line_number, fields[f].column) + "duplicate column " +
                            quoted(fields[f].text));
        }
        slot = static_cast<int>(f);
      }
      std::string missing;
      int missing_count = 0;
      for (std::size_t c = 0; c < kColumns.size(); ++c) {
        if (field_of_column[c] >= 0) continue;
        missing += (missing_count++ == 0 ? "" : ", ") + quoted(kColumns[c]);
      }
      if (missing_count > 0) {
        return R::failure(at_line(line_number) +
                          (missing_count == 1 ? "missing column " : "missing columns ") + missing +
                          " (expected " + std::string(kExpectedHeader) + ")");
      }
      continue;
    }

    if (fields.size() != field_count) {
      return R::failure(at_line(line_number) + "expected " + std::to_string(field_count) +
                        " fields, found " + std::to_string(fields.size()));
    }
    double time_s = 0.0;
    model::StateVector state;
    for (int c = 0; c < kSegmentColumn; ++c) {
      const Field& field = fields[field_of_column[c]];
      const std::optional<double> value = parse_number(field.text);
      if (!value || !std::isfinite(*value)) {
        return R::failure(at_cell(line_number, field.column) + "column " + quoted(kColumns[c]) +
                          ": " + quoted(field.text) +
                          (value ? " is not a finite number" : " is not a number"));
      }
      const double limit = c == 1 + model::state::v ? kMaxSpeedMps : kMaxMagnitude;
      if (std::abs(*value) > limit) {
        return R::failure(at_cell(line_number, field.column) + "column " + quoted(kColumns[c]) +
                          ": " + quoted(field.text) + " is outside [-" + shortest(limit) + ", " +
                          shortest(limit) + "]");
      }
      if (c == kTimeColumn) {
        time_s = *value;
      } else {
        state(c - 1) = *value;
      }
    }
    const Field& segment_field = fields[field_of_column[kSegmentColumn]];
    Segment segment = Segment::straight;
    if (segment_field.text == segment_name(Segment::curve)) {
      segment = Segment::curve;
    } else if (segment_field.text != segment_name(Segment::straight)) {
      return R::failure(at_cell(line_number, segment_field.column) + "column 'segment': " +
                        quoted(segment_field.text) + " is neither 'straight' nor 'curve'");
    }
    const Field& time_field = fields[field_of_column[kTimeColumn]];
    if (!reference.times_s_.empty()) {
      if (!(time_s > reference.times_s_.back())) {
        return R::failure(at_cell(line_number, time_field.column) + "time " +
                          std::string(time_field.text) + " is not after " + previous_time_text +
                          " on line " + std::to_string(previous_time_line) +
                          "; times must increase strictly");
      }
      // Unwrap: each yaw angle moves by at most pi from the previous row.
      for (const int yaw : {model::state::psit, model::state::psii}) {
        const double previous = reference.states_.back()(yaw);
        state(yaw) = previous + std::remainder(state(yaw) - previous, 2.0 * std::numbers::pi);
      }
    }
    previous_time_text = std::string(time_field.text);
    previous_time_line = line_number;
    reference.times_s_.push_back(time_s);
    reference.states_.push_back(state);
    reference.segments_.push_back(segment);
  }
  if (in.bad()) return R::failure(file + ": read error");
  if (header_line == 0) {
    return R::failure(file + ": no header line (expected " + std::string(kExpectedHeader) + ")");
  }
  if (reference.times_s_.empty()) {
    return R::failure(at_line(header_line) + "the header is not followed by any data row");
  }
  return R::success(std::move(reference));
}

ReferencePoint CsvReference::at(double time_s) const noexcept {
  ReferencePoint point;
  point.time_s = time_s;
  const std::size_t last = times_s_.size() - 1;
  if (!(time_s > times_s_.front())) {  // also NaN: the first row
    point.state = states_.front();
    point.segment = segments_.front();
    return point;
  }
  if (time_s >= times_s_[last]) {
    point.state = states_[last];
    point.segment = segments_[last];
    if (time_s > times_s_[last]) point.state(model::state::v) = 0.0;
    return point;
  }
  // Row k is the last at or before time_s; k < last here.
  const std::size_t k =
      static_cast<std::size_t>(std::upper_bound(times_s_.begin(), times_s_.end(), time_s) -
                               times_s_.begin()) -
      1;
  const double f = (time_s - times_s_[k]) / (times_s_[k + 1] - times_s_[k]);
  point.state = (1.0 - f) * states_[k] + f * states_[k + 1];
  point.segment = segments_[k];
  return point;
}

Result<std::size_t> write_csv(const Reference& reference, double period_s,
                              const std::filesystem::path& path) {
  using R = Result<std::size_t>;
  const std::string file = path.string();
  if (!(std::isfinite(period_s) && period_s >= kMinPeriodS)) {
    return R::failure(file + ": period_s must be a finite number >= " + shortest(kMinPeriodS) +
                      ", got " + shortest(period_s));
  }
  const double duration_s = reference.duration_s();
  if (!(std::isfinite(duration_s) && duration_s >= 0.0)) {
    return R::failure(file + ": the reference's duration " + shortest(duration_s) +
                      " s is not a finite number >= 0");
  }
  if (duration_s / period_s + 2.0 > kMaxRows) {
    const auto rows = static_cast<long long>(std::floor(duration_s / period_s)) + 2;
    return R::failure(file + ": " + std::to_string(rows) + " rows exceed the limit of " +
                      std::to_string(static_cast<long long>(kMaxRows)) + "; use a larger period_s");
  }
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return R::failure(file + ": cannot open for writing");

  out << kExpectedHeader << '\n';
  std::size_t rows = 0;
  auto write_row = [&](double time_s) {
    const ReferencePoint point = reference.at(time_s);
    out << shortest(time_s);
    for (int i = 0; i < model::kStateSize; ++i) out << ',' << shortest(point.state(i));
    out << ',' << segment_name(point.segment) << '\n';
    ++rows;
  };
  for (std::size_t k = 0;; ++k) {
    const double time_s =
        std::round(static_cast<double>(k) * period_s / kTimeQuantumS) * kTimeQuantumS;
    if (!(time_s < duration_s - kTimeQuantumS)) break;
    write_row(time_s);
  }
  write_row(duration_s);
  out.close();
  if (!out) return R::failure(file + ": write failed");
  return R::success(rows);
}

}  // namespace furrow::reference
