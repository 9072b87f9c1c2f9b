#pragma once
// summary.json's tracking blocks and the operating-envelope members (docs/outputs.md).

#include <string>

#include "furrow/runtime/envelope_metrics.hpp"
#include "furrow/runtime/run_metrics.hpp"

namespace furrow::runtime {

/// {"straight_mean_m", "curve_mean_m", "mean_m", "max_m", "straight_max_m", "curve_max_m",
/// "samples"} of one body.
std::string tracking_json(const TrackingError& error);
/// tracking.after_start: the settle time and both bodies' tracking from it on.
std::string after_start_json(const EnvelopeMetrics& metrics);
/// The "left_track", "steering_at_bound", "gnss_outages" and "estimation" members, each line indented by two
/// spaces and ending with ",\n".
std::string envelope_members_json(const EnvelopeMetrics& metrics);

}  // namespace furrow::runtime
