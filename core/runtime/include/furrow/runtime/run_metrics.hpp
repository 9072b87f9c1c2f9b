#pragma once
// Accumulators for what summary.json reports: Euclidean tracking error per body and segment
// (paper Sec. V), and mean, max and percentiles of each timed phase. Constant-time,
// allocation-free updates.

#include <algorithm>
#include <array>
#include <cmath>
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

/// Mean, max and percentiles of a time in microseconds. The percentiles come from a histogram
/// of 1 %-wide logarithmic bins from 0.1 us to 100 s (times outside go to the end bins), so a
/// percentile is within 0.5 % of a sample's value (clamped to the max); the bins are a fixed
/// array, so add() neither allocates nor depends on the run's length.
class TimeDistribution {
 public:
  static constexpr double kLowest_us = 0.1;
  static constexpr double kBinRatio = 1.01;
  static constexpr int kBins = 2083;  ///< ceil(log(1e9) / log(1.01)): 0.1 us to 100 s.

  void add(double value_us) noexcept {
    moments_.add(value_us);
    ++bins_[static_cast<std::size_t>(bin_of(value_us))];
  }
  std::uint64_t count() const noexcept { return moments_.count(); }
  double mean() const noexcept { return moments_.mean(); }
  double max() const noexcept { return moments_.max(); }
  /// The value below which a share `q` (0 < q <= 1) of the samples lie: the geometric centre of
  /// the bin holding the ceil(q n)-th smallest sample, at most max() (the max itself in the
  /// last bin). NaN when empty.
  double percentile(double q) const noexcept {
    const std::uint64_t n = count();
    if (n == 0) return std::numeric_limits<double>::quiet_NaN();
    const auto rank = std::max<std::uint64_t>(
        1, static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(n))));
    std::uint64_t seen = 0;
    for (int i = 0; i < kBins; ++i) {
      seen += bins_[static_cast<std::size_t>(i)];
      if (seen < rank) continue;
      // The last bin also holds everything beyond 100 s: the max is the one value known there.
      if (i == kBins - 1) return max();
      return std::min(max(), kLowest_us * std::pow(kBinRatio, i + 0.5));
    }
    return max();
  }
  double p50() const noexcept { return percentile(0.50); }
  double p99() const noexcept { return percentile(0.99); }

 private:
  static int bin_of(double value_us) noexcept {
    if (!(value_us > kLowest_us)) return 0;
    const double bin = std::floor(std::log(value_us / kLowest_us) / std::log(kBinRatio));
    return bin < kBins - 1 ? static_cast<int>(bin) : kBins - 1;
  }

  MeanMax moments_;
  std::array<std::uint32_t, kBins> bins_{};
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
