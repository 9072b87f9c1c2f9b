#include "furrow/runtime/run_settings.hpp"

#include <cmath>
#include <memory>
#include <numbers>

namespace furrow::runtime {

namespace {
/// A start pose beyond 10,000 km is a typo (UTM northings still fit); it also keeps the
/// reference's arithmetic far from overflow.
constexpr double kMaxStartCoordinateM = 1e7;

std::filesystem::path resolve(const std::string& text, const std::filesystem::path& base) {
  const std::filesystem::path path(text);
  return path.is_absolute() ? path : (base / path).lexically_normal();
}
/// run.settle_s and the keys that judge the operating envelope (docs/outputs.md).
void add_envelope_keys(ParameterSchema& schema) {
  const EnvelopeSettings envelope;
  schema.add({.key = "settle_s",
              .type = ParameterType::real,
              .default_value = envelope.settle_s,
              .minimum = 0.0,
              .maximum = 86400.0,
              .unit = "s",
              .doc = "summary.json's after_start figures count the ticks from this time on."});
  schema.add({.key = "left_track_m",
              .type = ParameterType::real,
              .default_value = envelope.left_track_m,
              .minimum = 0.001,
              .maximum = 1000.0,
              .unit = "m",
              .doc = "A tractor or trailer error above this after settle_s has left the track."});
  schema.add({.key = "estimation_settle_s",
              .type = ParameterType::real,
              .default_value = envelope.estimation_settle_s,
              .minimum = 0.0,
              .maximum = 86400.0,
              .unit = "s",
              .doc = "summary.json's estimation.*.settled figures count the ticks after settle_s "
                     "and this long after the simulated traction last changed."});
  const GnssOutageSettings outage;
  schema.add({.key = "gnss_outage_min_s",
              .type = ParameterType::real,
              .default_value = outage.min_s,
              .minimum = 0.0,
              .maximum = 86400.0,
              .unit = "s",
              .doc = "A gap in the GNSS fix at least this long is an outage: it and its recovery "
                     "are judged by summary.json's gnss_outages, not by the after_start figures."});
  schema.add({.key = "gnss_recovery_allowance_s",
              .type = ParameterType::real,
              .default_value = outage.allowance_s,
              .minimum = 0.0,
              .maximum = 86400.0,
              .unit = "s",
              .doc = "The longest recovery after the fix returns; past it the ticks count in the "
                     "after_start figures again and the outage is unrecovered."});
  schema.add({.key = "gnss_recovered_m",
              .type = ParameterType::real,
              .default_value = outage.recovered_m,
              .minimum = 0.001,
              .maximum = 1000.0,
              .unit = "m",
              .doc = "Both bodies under this error, for gnss_recovery_hold_s, have recovered."});
  schema.add({.key = "gnss_recovery_hold_s",
              .type = ParameterType::real,
              .default_value = outage.hold_s,
              .minimum = 0.0,
              .maximum = 86400.0,
              .unit = "s",
              .doc = "How long both bodies must stay under gnss_recovered_m to have recovered."});
}

}  // namespace

ParameterSchema run_schema() {
  ParameterSchema schema;
  schema.add({.key = "period_s",
              .type = ParameterType::real,
              .default_value = 0.2,
              .minimum = 0.001,
              .maximum = 10.0,
              .unit = "s",
              .doc = "Control period (the paper: 0.2 s)."});
  schema.add({.key = "duration_s",
              .type = ParameterType::real,
              .default_value = 0.0,
              .minimum = 0.0,
              .maximum = 86400.0,
              .unit = "s",
              .doc = "Run length; 0 runs to the end of the reference."});
  schema.add({.key = "mode",
              .type = ParameterType::string,
              .default_value = std::string("fast"),
              .choices = {"fast", "realtime"},
              .doc = "fast: deterministic, as fast as possible; realtime: wall-clock periodic."});
  schema.add({.key = "seed",
              .type = ParameterType::integer,
              .default_value = std::int64_t{1},
              .minimum = 0.0,
              .doc = "Seed handed to every plugin (noise, dropouts)."});
  schema.add({.key = "progress",
              .type = ParameterType::boolean,
              .default_value = true,
              .doc = "Show a progress bar on stderr when it is a terminal."});
  schema.add({.key = "deadline_fraction",
              .type = ParameterType::real,
              .default_value = 1.0,
              .minimum = 0.01,
              .maximum = 1.0,
              .doc = "Computation beyond this fraction of the period counts as a deadline miss."});
  schema.add({.key = "fault_tolerance_ticks",
              .type = ParameterType::integer,
              .default_value = std::int64_t{5},
              .minimum = 1.0,
              .maximum = 1000.0,
              .doc = "Consecutive failed hardware writes after which the run stops (failed reads "
                     "are judged by sensor_timeout_s)."});
  schema.add({.key = "max_consecutive_failures",
              .type = ParameterType::integer,
              .default_value = std::int64_t{10},
              .minimum = 1.0,
              .maximum = 100000.0,
              .doc = "Consecutive ticks with fresh data but no usable command (estimator or "
                     "controller failed, non-finite, or late) after which the run stops with a "
                     "safe stop (exit code 6)."});
  schema.add({.key = "max_fallback_share",
              .type = ParameterType::real,
              .default_value = 0.25,
              .minimum = 0.0,
              .maximum = 1.0,
              .doc = "A run that completes with a larger share of its ticks on the fallback "
                     "command exits with code 12 (too_many_fallbacks) instead of 0."});
  schema.add({.key = "estimator_unhealthy_ticks",
              .type = ParameterType::integer,
              .default_value = std::int64_t{25},
              .minimum = 0.0,
              .maximum = 100000.0,
              .doc = "Consecutive ticks on which the estimator reports itself unhealthy (feedback "
                     "failed or non-finite, or degraded with a valid GNSS fix in the measurement: "
                     "its innovation test rejected it) after which the run stops with a safe stop "
                     "(exit code 6); 0 never stops for this."});
  schema.add({.key = "parallel_prepare",
              .type = ParameterType::boolean,
              .default_value = false,
              .doc = "Run the estimator's and the controller's preparations concurrently, on the "
                     "loop thread and a worker thread; the results are the same."});
  schema.add({.key = "sensor_timeout_s",
              .type = ParameterType::real,
              .default_value = 1.0,
              .minimum = 0.001,
              .maximum = 3600.0,
              .unit = "s",
              .doc = "Hardware reads without fresh data for longer than this end the run with a "
                     "safe stop (exit code 8)."});
  schema.add({.key = "phase_deadline_action",
              .type = ParameterType::string,
              .default_value = std::string("fallback"),
              .choices = {"fallback", "log"},
              .doc = "realtime: a feedback phase longer than deadline_fraction x period sends the "
                     "fallback command (fallback) or is only counted (log)."});
  schema.add({.key = "realtime_priority",
              .type = ParameterType::integer,
              .default_value = std::int64_t{0},
              .minimum = 0.0,
              .maximum = 99.0,
              .doc = "realtime: SCHED_FIFO priority of the loop and worker threads; 0 leaves "
                     "the scheduling alone; without permission the run warns and continues."});
  schema.add({.key = "loop_cpu",
              .type = ParameterType::integer,
              .default_value = std::int64_t{-1},
              .minimum = -1.0,
              .maximum = 1023.0,
              .doc = "realtime: CPU the loop thread is pinned to; -1 does not pin."});
  schema.add({.key = "worker_cpu",
              .type = ParameterType::integer,
              .default_value = std::int64_t{-1},
              .minimum = -1.0,
              .maximum = 1023.0,
              .doc = "realtime with parallel_prepare: CPU the preparation worker is pinned to; "
                     "-1 does not pin."});
  add_envelope_keys(schema);
  return schema;
}

ParameterSchema vehicle_schema() {
  const model::VehicleConstants paper;
  ParameterSchema schema;
  schema.add({.key = "tractor_wheelbase_m",
              .type = ParameterType::real,
              .default_value = paper.tractor_wheelbase_m,
              .minimum = 0.1,
              .maximum = 20.0,
              .unit = "m",
              .doc = "L^t: tractor front to rear wheels."});
  schema.add(
      {.key = "trailer_length_m",
       .type = ParameterType::real,
       .default_value = paper.trailer_length_m,
       .minimum = 0.1,
       .maximum = 20.0,
       .unit = "m",
       .doc = "L^i: trailer hinge (forward) or joint RJ2 (drawbar) to the trailer's wheel."});
  schema.add({.key = "hitch_offset_m",
              .type = ParameterType::real,
              .default_value = paper.hitch_offset_m,
              .minimum = 0.0,
              .maximum = 20.0,
              .unit = "m",
              .doc = "L^d: tractor rear wheel to the hinge (forward) or to RJ2 (drawbar)."});
  schema.add({.key = "hitch_layout",
              .type = ParameterType::string,
              .default_value = std::string("forward"),
              .choices = {"forward", "drawbar"},
              .doc = "forward: trailer hinged L^d ahead of the tractor's rear wheel (eq. 1's "
                     "kinematics); drawbar: RJ1 at the rear wheel, drawbar L^d to RJ2 "
                     "(docs/model.md)."});
  schema.add({.key = "speed_time_constant_s",
              .type = ParameterType::real,
              .default_value = paper.speed_time_constant_s,
              .minimum = 0.01,
              .maximum = 100.0,
              .unit = "s",
              .doc = "tau of the wheel-speed model."});
  schema.add({.key = "hydrostat_gain_mps_per_pct",
              .type = ParameterType::real,
              .default_value = paper.hydrostat_gain_mps_per_pct,
              .minimum = 1e-5,
              .maximum = 1.0,
              .unit = "m/s/%",
              .doc = "K: steady-state speed per % hydrostat."});
  const EnvelopeSettings envelope;
  schema.add({.key = "tractor_steer_limit_rad",
              .type = ParameterType::real,
              .default_value = envelope.tractor_steer_limit_rad,
              .minimum = 0.001,
              .maximum = 1.5,
              .unit = "rad",
              .doc = "Tractor steering stop (the sim's default); commands at it are counted in "
                     "summary.json's steering_at_bound."});
  schema.add({.key = "trailer_steer_limit_rad",
              .type = ParameterType::real,
              .default_value = envelope.trailer_steer_limit_rad,
              .minimum = 0.001,
              .maximum = 1.5,
              .unit = "rad",
              .doc = "Trailer steering stop (the sim's default); counted likewise."});
  const CommandBounds bounds;
  schema.add({.key = "tractor_steer_rate_limit_rad_per_s",
              .type = ParameterType::real,
              .default_value = bounds.tractor_steer_rate_rad_per_s,
              .minimum = 0.001,
              .maximum = 100.0,
              .unit = "rad/s",
              .doc = "Tractor steering rate limit (the sim's default): after a switch between "
                     "controllers the core ramps the steering command at this rate."});
  schema.add({.key = "trailer_steer_rate_limit_rad_per_s",
              .type = ParameterType::real,
              .default_value = bounds.trailer_steer_rate_rad_per_s,
              .minimum = 0.001,
              .maximum = 100.0,
              .unit = "rad/s",
              .doc = "Trailer steering rate limit (the sim's default); ramped likewise."});
  schema.add({.key = "hydrostat_rate_limit_pct_per_s",
              .type = ParameterType::real,
              .default_value = bounds.hydrostat_rate_pct_per_s,
              .minimum = 0.001,
              .maximum = 1e4,
              .unit = "%/s",
              .doc = "Hydrostat rate limit (the sim's default): after a switch between "
                     "controllers the core ramps a rising hydrostat command at this rate (a "
                     "falling one passes: less drive is the safe side)."});
  return schema;
}

ParameterSchema reference_schema() {
  const ReferenceSettings defaults;
  ParameterSchema schema;
  schema.add({.key = "type",
              .type = ParameterType::string,
              .default_value = defaults.type,
              .choices = {"figure8", "field_rows", "csv"},
              .doc = "Reference trajectory kind."});
  schema.add({.key = "straight_length_m",
              .type = ParameterType::real,
              .default_value = defaults.straight_length_m,
              .minimum = 1.0,
              .maximum = 1000.0,
              .unit = "m",
              .doc = "figure8: length of each straight line."});
  schema.add({.key = "curve_radius_m",
              .type = ParameterType::real,
              .default_value = defaults.curve_radius_m,
              .minimum = 0.5,
              .maximum = 500.0,
              .unit = "m",
              .doc = "figure8: radius of the two curves."});
  schema.add({.key = "speed_mps",
              .type = ParameterType::real,
              .default_value = defaults.speed_mps,
              .minimum = 0.05,
              .maximum = 2.0,
              .unit = "m/s",
              .doc = "figure8, field_rows: reference speed (the simulated wheel speed caps at "
                     "100 % hydrostat x vehicle.hydrostat_gain_mps_per_pct = 1.6 m/s)."});
  schema.add({.key = "laps",
              .type = ParameterType::integer,
              .default_value = std::int64_t{1},
              .minimum = 1.0,
              .maximum = 1000.0,
              .doc = "figure8: number of laps."});
  schema.add({.key = "start_x_m",
              .type = ParameterType::real,
              .default_value = 0.0,
              .minimum = -kMaxStartCoordinateM,
              .maximum = kMaxStartCoordinateM,
              .unit = "m",
              .doc = "figure8, field_rows: x of the tractor at t = 0, the start of the first "
                     "straight or row."});
  schema.add({.key = "start_y_m",
              .type = ParameterType::real,
              .default_value = 0.0,
              .minimum = -kMaxStartCoordinateM,
              .maximum = kMaxStartCoordinateM,
              .unit = "m",
              .doc = "figure8, field_rows: y of the tractor at t = 0, the start of the first "
                     "straight or row."});
  schema.add({.key = "start_heading_rad",
              .type = ParameterType::real,
              .default_value = 0.0,
              .minimum = -2.0 * std::numbers::pi,
              .maximum = 2.0 * std::numbers::pi,
              .unit = "rad",
              .doc = "figure8, field_rows: direction of the first straight or row."});
  schema.add({.key = "first_turn",
              .type = ParameterType::string,
              .default_value = std::string("left"),
              .choices = {"left", "right"},
              .doc = "figure8, field_rows: direction of the first curve or headland turn; the "
                     "next turns the other way."});
  schema.add({.key = "rows",
              .type = ParameterType::integer,
              .default_value = std::int64_t{defaults.rows},
              .minimum = 1.0,
              .maximum = 1000.0,
              .doc = "field_rows: number of parallel rows driven."});
  schema.add({.key = "row_length_m",
              .type = ParameterType::real,
              .default_value = defaults.row_length_m,
              .minimum = 1.0,
              .maximum = 10000.0,
              .unit = "m",
              .doc = "field_rows: length of each row."});
  schema.add({.key = "row_spacing_m",
              .type = ParameterType::real,
              .default_value = defaults.row_spacing_m,
              .minimum = 0.0,
              .maximum = 1000.0,
              .unit = "m",
              .doc = "field_rows: distance between neighbouring rows; at least 2 turn_radius_m "
                     "makes the headland turns semicircles, less makes them bulb turns."});
  schema.add({.key = "turn_radius_m",
              .type = ParameterType::real,
              .default_value = defaults.turn_radius_m,
              .minimum = 0.5,
              .maximum = 500.0,
              .unit = "m",
              .doc = "field_rows: the tightest radius a headland turn may use."});
  schema.add({.key = "path",
              .type = ParameterType::string,
              .default_value = std::string(),
              .doc = "csv: trajectory file (t,xt,yt,psit,xi,yi,psii,v,segment), relative to "
                     "the file that sets it; only with type = \"csv\"."});
  return schema;
}

ParameterSchema plugins_schema() {
  ParameterSchema schema;
  schema.add({.key = "search_paths",
              .type = ParameterType::string,
              .default_value = std::string(),
              .doc = "Extra plugin directories, ':'-separated, relative to the config file; "
                     "searched before FURROW_PLUGIN_PATH and the built-in directories."});
  return schema;
}

RunSettings run_settings_from(const ParameterSet& values) {
  RunSettings settings;
  settings.period_s = values.real("period_s");
  settings.duration_s = values.real("duration_s");
  settings.mode = values.string("mode") == "realtime" ? ClockMode::realtime : ClockMode::fast;
  settings.seed = static_cast<std::uint64_t>(values.integer("seed"));
  settings.progress = values.boolean("progress");
  settings.deadline_fraction = values.real("deadline_fraction");
  settings.fault_tolerance_ticks =
      static_cast<std::uint64_t>(values.integer("fault_tolerance_ticks"));
  settings.max_consecutive_failures =
      static_cast<std::uint64_t>(values.integer("max_consecutive_failures"));
  settings.max_fallback_share = values.real("max_fallback_share");
  settings.estimator_unhealthy_ticks =
      static_cast<std::uint64_t>(values.integer("estimator_unhealthy_ticks"));
  settings.parallel_prepare = values.boolean("parallel_prepare");
  settings.sensor_timeout_s = values.real("sensor_timeout_s");
  settings.phase_deadline_action = values.string("phase_deadline_action") == "log"
                                       ? PhaseDeadlineAction::log
                                       : PhaseDeadlineAction::fallback;
  settings.realtime_priority = static_cast<int>(values.integer("realtime_priority"));
  settings.loop_cpu = static_cast<int>(values.integer("loop_cpu"));
  settings.worker_cpu = static_cast<int>(values.integer("worker_cpu"));
  settings.envelope.settle_s = values.real("settle_s");
  settings.envelope.left_track_m = values.real("left_track_m");
  settings.envelope.estimation_settle_s = values.real("estimation_settle_s");
  settings.envelope.gnss_outage = {
      values.real("gnss_outage_min_s"), values.real("gnss_recovery_allowance_s"),
      values.real("gnss_recovered_m"), values.real("gnss_recovery_hold_s")};
  return settings;
}

model::VehicleConstants vehicle_constants_from(const ParameterSet& values) {
  model::VehicleConstants constants;
  constants.tractor_wheelbase_m = values.real("tractor_wheelbase_m");
  constants.trailer_length_m = values.real("trailer_length_m");
  constants.hitch_offset_m = values.real("hitch_offset_m");
  constants.speed_time_constant_s = values.real("speed_time_constant_s");
  constants.hydrostat_gain_mps_per_pct = values.real("hydrostat_gain_mps_per_pct");
  constants.hitch_layout = values.string("hitch_layout") == "drawbar" ? model::HitchLayout::drawbar
                                                                      : model::HitchLayout::forward;
  return constants;
}

void steering_limits_from(const ParameterSet& vehicle_values, EnvelopeSettings& settings) {
  settings.tractor_steer_limit_rad = vehicle_values.real("tractor_steer_limit_rad");
  settings.trailer_steer_limit_rad = vehicle_values.real("trailer_steer_limit_rad");
}

CommandBounds command_bounds_from(const ParameterSet& vehicle_values) {
  CommandBounds bounds;
  bounds.tractor_steer_limit_rad = vehicle_values.real("tractor_steer_limit_rad");
  bounds.trailer_steer_limit_rad = vehicle_values.real("trailer_steer_limit_rad");
  bounds.tractor_steer_rate_rad_per_s = vehicle_values.real("tractor_steer_rate_limit_rad_per_s");
  bounds.trailer_steer_rate_rad_per_s = vehicle_values.real("trailer_steer_rate_limit_rad_per_s");
  bounds.hydrostat_rate_pct_per_s = vehicle_values.real("hydrostat_rate_limit_pct_per_s");
  return bounds;
}

ReferenceSettings reference_settings_from(const ParameterSet& values,
                                          const std::filesystem::path& base_directory) {
  ReferenceSettings settings;
  settings.type = values.string("type");
  settings.straight_length_m = values.real("straight_length_m");
  settings.curve_radius_m = values.real("curve_radius_m");
  settings.speed_mps = values.real("speed_mps");
  settings.laps = static_cast<int>(values.integer("laps"));
  settings.start_x_m = values.real("start_x_m");
  settings.start_y_m = values.real("start_y_m");
  settings.start_heading_rad = values.real("start_heading_rad");
  settings.first_turn_left = values.string("first_turn") == "left";
  settings.rows = static_cast<int>(values.integer("rows"));
  settings.row_length_m = values.real("row_length_m");
  settings.row_spacing_m = values.real("row_spacing_m");
  settings.turn_radius_m = values.real("turn_radius_m");
  if (!values.string("path").empty()) {
    settings.csv_path = resolve(values.string("path"), base_directory);
  }
  return settings;
}

std::vector<std::filesystem::path> plugin_paths_from(const ParameterSet& values,
                                                     const std::filesystem::path& base_directory) {
  std::vector<std::filesystem::path> paths;
  const std::string& text = values.string("search_paths");
  std::size_t begin = 0;
  while (begin <= text.size()) {
    const std::size_t end = std::min(text.find(':', begin), text.size());
    if (end > begin) paths.push_back(resolve(text.substr(begin, end - begin), base_directory));
    begin = end + 1;
  }
  return paths;
}

}  // namespace furrow::runtime
