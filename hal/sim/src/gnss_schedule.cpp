#include "furrow/sim/gnss_schedule.hpp"

#include <utility>

namespace furrow::sim {

GnssSchedule::GnssSchedule(std::vector<TimeWindow> dropouts, std::vector<OutlierBurst> outliers)
    : dropouts_(std::move(dropouts)), outliers_(std::move(outliers)) {}

bool GnssSchedule::in_dropout(double time_s) const noexcept {
  for (const TimeWindow& window : dropouts_) {
    if (window.contains(time_s)) return true;
  }
  return false;
}

bool GnssSchedule::in_outlier(double time_s) const noexcept {
  for (const OutlierBurst& burst : outliers_) {
    if (burst.window.contains(time_s)) return true;
  }
  return false;
}

double GnssSchedule::outlier_offset_m(double time_s) const noexcept {
  double offset = 0.0;
  for (const OutlierBurst& burst : outliers_) {
    if (burst.window.contains(time_s)) offset += burst.offset_m;
  }
  return offset;
}

}  // namespace furrow::sim
