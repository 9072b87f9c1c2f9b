#pragma once
// A reference read from a CSV file, and the writer that exports any reference to that format.
//
// Format: a header naming the columns t,xt,yt,psit,xi,yi,psii,v,segment (any order, each once),
// then one row per instant: time in s (strictly increasing), positions in m, yaw angles in rad,
// speed in m/s, segment `straight` or `curve`. Blank lines and lines starting with '#' are
// ignored; fields may be padded with spaces.

#include <cstddef>
#include <filesystem>
#include <vector>

#include "furrow/reference/reference.hpp"
#include "furrow/reference/result.hpp"

namespace furrow::reference {

class CsvReference final : public Reference {
 public:
  /// Reads and validates the whole file. Errors read "file:line: message" or
  /// "file:line:col: message" (1-based line and character column).
  static Result<CsvReference> load(const std::filesystem::path& path);

  /// Linear interpolation between rows; yaw angles were unwrapped at load (consecutive rows
  /// differ by less than pi), so the interpolated heading takes the short way and is continuous.
  /// The segment is that of the last row at or before `time_s`. Before the first row: the first
  /// row; after the last: the last row with v = 0. time_s of the result is the requested time.
  /// O(log n), allocation-free.
  ReferencePoint at(double time_s) const noexcept override;
  /// Time of the last row, s.
  double duration_s() const noexcept override { return times_s_.back(); }

  std::size_t size() const noexcept { return times_s_.size(); }
  double start_s() const noexcept { return times_s_.front(); }

 private:
  CsvReference() = default;
  std::vector<double> times_s_;
  std::vector<model::StateVector> states_;
  std::vector<Segment> segments_;
};

/// Samples `reference` at t = 0, period_s, 2 period_s, ... and at duration_s(), and writes them in
/// the format CsvReference::load reads (shortest round-trip decimal form). Returns the number of
/// data rows written.
Result<std::size_t> write_csv(const Reference& reference, double period_s,
                              const std::filesystem::path& path);

}  // namespace furrow::reference
