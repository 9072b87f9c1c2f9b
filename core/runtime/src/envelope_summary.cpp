#include "envelope_summary.hpp"

#include "json_text.hpp"

namespace furrow::runtime {

namespace {

std::string steering_json(const SteeringAtLimit& counts) {
  return "\"ticks\": " + std::to_string(counts.ticks) +
         ", \"tractor_share\": " + json_number(counts.tractor_share()) +
         ", \"trailer_share\": " + json_number(counts.trailer_share());
}

/// |estimate - truth| of one parameter per segment, as tracking_json does for positions.
std::string estimation_error_json(const TrackingError& error) {
  return "\"straight_mean_abs\": " + json_number(error.straight().mean()) +
         ", \"curve_mean_abs\": " + json_number(error.curve().mean()) +
         ", \"mean_abs\": " + json_number(error.all().mean()) +
         ", \"max_abs\": " + json_number(error.all().max()) +
         ", \"samples\": " + std::to_string(error.all().count());
}

std::string estimation_json(const EnvelopeMetrics& metrics) {
  std::string json = "{";
  for (std::size_t i = 0; i < kEstimatedTraction.size(); ++i) {
    json += i ? ",\n    " : "\n    ";
    json += json_string(model::kParameterNames[kEstimatedTraction[i]]) + ": {" +
            estimation_error_json(metrics.estimation_error(i)) + ", \"after_start\": {" +
            estimation_error_json(metrics.estimation_error_after_start(i)) + "}, \"settled\": {" +
            estimation_error_json(metrics.estimation_error_settled(i)) + "}}";
  }
  return json + "\n  }";
}

std::string gnss_outages_json(const GnssOutageMetrics& outages) {
  const GnssOutageSettings& settings = outages.settings();
  return "{\"min_s\": " + json_number(settings.min_s) +
         ", \"allowance_s\": " + json_number(settings.allowance_s) +
         ", \"recovered_m\": " + json_number(settings.recovered_m) +
         ", \"hold_s\": " + json_number(settings.hold_s) +
         ",\n    \"count\": " + std::to_string(outages.count()) +
         ", \"unrecovered\": " + std::to_string(outages.unrecovered()) +
         ", \"worst_recovery_s\": " + json_number(outages.worst_recovery_s()) +
         ", \"max_m\": " + json_number(outages.max_m()) + "}";
}

}  // namespace

std::string tracking_json(const TrackingError& error) {
  return "{\"straight_mean_m\": " + json_number(error.straight().mean()) +
         ", \"curve_mean_m\": " + json_number(error.curve().mean()) +
         ", \"mean_m\": " + json_number(error.all().mean()) +
         ", \"max_m\": " + json_number(error.all().max()) +
         ", \"straight_max_m\": " + json_number(error.straight().max()) +
         ", \"curve_max_m\": " + json_number(error.curve().max()) +
         ", \"samples\": " + std::to_string(error.all().count()) + "}";
}

std::string after_start_json(const EnvelopeMetrics& metrics) {
  return "{\"settle_s\": " + json_number(metrics.settings().settle_s) +
         ",\n      \"tractor\": " + tracking_json(metrics.tractor_after_start()) +
         ",\n      \"trailer\": " + tracking_json(metrics.trailer_after_start()) + "}";
}

std::string envelope_members_json(const EnvelopeMetrics& metrics) {
  const EnvelopeSettings& settings = metrics.settings();
  return "  \"left_track\": {\"limit_m\": " + json_number(settings.left_track_m) +
         ", \"left\": " + (metrics.left_track() ? "true" : "false") +
         ", \"first_s\": " + json_number(metrics.left_track_time_s()) + "},\n" +
         "  \"steering_at_bound\": {\"tractor_limit_rad\": " +
         json_number(settings.tractor_steer_limit_rad) +
         ", \"trailer_limit_rad\": " + json_number(settings.trailer_steer_limit_rad) + ", " +
         steering_json(metrics.steering()) + ",\n    \"after_start\": {" +
         steering_json(metrics.steering_after_start()) + "}},\n" +
         "  \"gnss_outages\": " + gnss_outages_json(metrics.gnss_outages()) + ",\n" +
         "  \"estimation\": " + estimation_json(metrics) + ",\n";
}

}  // namespace furrow::runtime
