#pragma once
// Accumulators for what summary.json reports: Euclidean tracking error per body and segment
// (paper Sec. V), and mean/max of each timed phase. Constant-time, allocation-free updates.

#include <algorithm>
#include <cstdint>
#include <limits>

#include "furrow/reference/reference.hpp"

namespace furrow::runtime {

class MeanMax {
 public:
  void add(double value) noexcept {
    sum_ += value;
    ++count_;
    max_ = std::max(max_, value);
  }
  std::uint64_t count() const noexcept { return count_; }
  /// NaN when empty.
  double mean() const noexcept {
    return count_ ? sum_ / static_cast<double>(count_) : std::numeric_limits<double>::quiet_NaN();
  }
  double max() const noexcept { return count_ ? max_ : std::numeric_limits<double>::quiet_NaN(); }

 private:
  double sum_ = 0.0;
  double max_ = -std::numeric_limits<double>::infinity();
  std::uint64_t count_ = 0;
};

/// Euclidean distance between a body's position and its reference at the same time.
class TrackingError {
 public:
  void add(reference::Segment segment, double error_m) noexcept {
    (segment == reference::Segment::straight ? straight_ : curve_).add(error_m);
    all_.add(error_m);
  }
  const MeanMax& straight() const noexcept { return straight_; }
  const MeanMax& curve() const noexcept { return curve_; }
  const MeanMax& all() const noexcept { return all_; }

 private:
  MeanMax straight_, curve_, all_;
};

}  // namespace furrow::runtime
