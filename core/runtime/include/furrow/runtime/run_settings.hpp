#pragma once
// The core's own config tables: [run], [vehicle], [reference], [plugins]. Their schemas use
// the same machinery as plugin schemas, so `furrow check` validates them the same way.

#include <cstdint>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "furrow/model/vehicle_constants.hpp"
#include "furrow/runtime/envelope_metrics.hpp"
#include "furrow/runtime/parameters.hpp"

namespace furrow::runtime {

enum class ClockMode { fast, realtime };

/// What a realtime feedback phase past its deadline does.
enum class PhaseDeadlineAction { fallback, log };

/// The actuator ranges every command the core writes lies in, and the steering rate limits a
/// switch between controllers is ramped at ([vehicle] table; defaults are the sim's).
struct CommandBounds {
  double tractor_steer_limit_rad = 35.0 * std::numbers::pi / 180.0;
  double trailer_steer_limit_rad = 25.0 * std::numbers::pi / 180.0;
  double hydrostat_min_pct = 0.0;
  double hydrostat_max_pct = 100.0;
  double tractor_steer_rate_rad_per_s = 0.5;
  double trailer_steer_rate_rad_per_s = 0.5;
  double hydrostat_rate_pct_per_s = 50.0;  ///< Rises faster than this are ramped at a switch.
};

struct RunSettings {
  double period_s = 0.2;
  double duration_s = 0.0;  ///< 0: the reference's duration.
  ClockMode mode = ClockMode::fast;
  std::uint64_t seed = 1;
  bool progress = true;  ///< Progress bar on stderr, when stderr is a terminal.
  /// A tick whose computation (read .. last prepare) exceeds this fraction of the period is a
  /// deadline miss.
  double deadline_fraction = 1.0;
  /// The run stops with a fault after this many consecutive failed hardware writes (reads are
  /// judged by the sensor watchdog).
  std::uint64_t fault_tolerance_ticks = 5;
  /// The run ends with a safe stop (a fault) after this many consecutive ticks that read fresh
  /// data but produced no usable command (the estimator or the controller failed, returned
  /// non-finite values or missed the phase deadline), so the vehicle never rolls on the
  /// fallback command for long.
  std::uint64_t max_consecutive_failures = 10;
  /// A run that completes with a larger share of its ticks on the fallback command ends with
  /// outcome too_many_fallbacks (exit code 12) instead of 0.
  double max_fallback_share = 0.25;
  /// The run ends with a safe stop (a fault) after this many consecutive ticks on which the
  /// estimator reported itself unhealthy: its feedback failed (failed status, exception,
  /// non-finite estimate), or it returned degraded although the measurement carried a valid
  /// GNSS fix (its innovation test rejected the fix). 0 never stops for this.
  std::uint64_t estimator_unhealthy_ticks = 25;
  /// Estimator and controller preparations run concurrently (a worker thread runs the
  /// controller's) instead of one after the other. The log is the same either way.
  bool parallel_prepare = false;
  /// Reads without fresh data (non-ok TickStatus) for longer than this end the run with a
  /// safe stop.
  double sensor_timeout_s = 1.0;
  /// Realtime mode: what a feedback phase (estimator + controller feedback) longer than
  /// deadline_fraction x period does: send the fallback command that tick, or only count it.
  PhaseDeadlineAction phase_deadline_action = PhaseDeadlineAction::fallback;
  /// Realtime mode: SCHED_FIFO priority of the loop and worker threads; 0 leaves the
  /// scheduling alone. Without the permission the run warns once and continues.
  int realtime_priority = 0;
  /// Realtime mode: CPU to pin the loop thread / the preparation worker to; -1 does not pin.
  int loop_cpu = -1;
  int worker_cpu = -1;
  /// What the envelope figures of summary.json count (settle time, track limit, steering stops).
  EnvelopeSettings envelope{};
  /// Commands outside these ranges are refused (the next controller's, or the hold command,
  /// is written instead).
  CommandBounds command_bounds{};
};

struct ReferenceSettings {
  std::string type = "figure8";  ///< "figure8", "field_rows" or "csv".
  double straight_length_m = 20.0;
  double curve_radius_m = 6.0;
  double speed_mps = 1.0;
  int laps = 1;
  double start_x_m = 0.0;
  double start_y_m = 0.0;
  double start_heading_rad = 0.0;
  bool first_turn_left = true;
  int rows = 4;                    ///< field_rows: rows driven.
  double row_length_m = 30.0;      ///< field_rows: length of each row.
  double row_spacing_m = 8.0;      ///< field_rows: between neighbouring rows' centre lines.
  double turn_radius_m = 4.0;      ///< field_rows: tightest headland turn radius.
  std::filesystem::path csv_path;  ///< Resolved against the defining file's directory.
};

ParameterSchema run_schema();
ParameterSchema vehicle_schema();
ParameterSchema reference_schema();
ParameterSchema plugins_schema();

RunSettings run_settings_from(const ParameterSet& values);
model::VehicleConstants vehicle_constants_from(const ParameterSet& values);
/// The steering stops from [vehicle] into `settings` (the rest of it comes from [run]).
void steering_limits_from(const ParameterSet& vehicle_values, EnvelopeSettings& settings);
/// The actuator ranges and steering rate limits from [vehicle].
CommandBounds command_bounds_from(const ParameterSet& vehicle_values);
ReferenceSettings reference_settings_from(const ParameterSet& values,
                                          const std::filesystem::path& base_directory);
std::vector<std::filesystem::path> plugin_paths_from(const ParameterSet& values,
                                                     const std::filesystem::path& base_directory);

}  // namespace furrow::runtime
