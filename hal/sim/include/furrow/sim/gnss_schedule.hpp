#pragma once
// When the GNSS fails: dropout windows (no fix) and outlier bursts (a fix offset by a fixed
// distance on every coordinate), to exercise estimators. Windows are [start, start + duration).

#include <vector>

namespace furrow::sim {

struct TimeWindow {
  double start_s = 0.0;
  double duration_s = 0.0;

  bool contains(double time_s) const noexcept {
    return time_s >= start_s && time_s < start_s + duration_s;
  }
};

struct OutlierBurst {
  TimeWindow window{};
  double offset_m = 0.0;  ///< Added to x^t, y^t, x^i and y^i.
};

class GnssSchedule {
 public:
  GnssSchedule(std::vector<TimeWindow> dropouts, std::vector<OutlierBurst> outliers);

  bool in_dropout(double time_s) const noexcept;
  bool in_outlier(double time_s) const noexcept;
  /// Sum of the offsets of every burst active at time_s (0 outside all bursts).
  double outlier_offset_m(double time_s) const noexcept;

 private:
  std::vector<TimeWindow> dropouts_;
  std::vector<OutlierBurst> outliers_;
};

}  // namespace furrow::sim
