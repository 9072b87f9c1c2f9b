#pragma once
// The core's own config tables: [run], [vehicle], [reference], [plugins]. Their schemas use
// the same machinery as plugin schemas, so `furrow check` validates them the same way.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "furrow/model/vehicle_constants.hpp"
#include "furrow/runtime/parameters.hpp"

namespace furrow::runtime {

enum class ClockMode { fast, realtime };

struct RunSettings {
  double period_s = 0.2;
  double duration_s = 0.0;  ///< 0: the reference's duration.
  ClockMode mode = ClockMode::fast;
  std::uint64_t seed = 1;
  bool progress = true;  ///< Progress bar on stderr, when stderr is a terminal.
  /// A tick whose computation (read .. last prepare) exceeds this fraction of the period is a
  /// deadline miss.
  double deadline_fraction = 1.0;
  /// The run stops with a fault after this many consecutive failed hardware calls.
  std::uint64_t fault_tolerance_ticks = 5;
};

struct ReferenceSettings {
  std::string type = "figure8";  ///< "figure8" or "csv".
  double straight_length_m = 20.0;
  double curve_radius_m = 6.0;
  double speed_mps = 1.0;
  int laps = 1;
  double start_x_m = 0.0;
  double start_y_m = 0.0;
  double start_heading_rad = 0.0;
  bool first_turn_left = true;
  std::filesystem::path csv_path;  ///< Resolved against the defining file's directory.
};

ParameterSchema run_schema();
ParameterSchema vehicle_schema();
ParameterSchema reference_schema();
ParameterSchema plugins_schema();

RunSettings run_settings_from(const ParameterSet& values);
model::VehicleConstants vehicle_constants_from(const ParameterSet& values);
ReferenceSettings reference_settings_from(const ParameterSet& values,
                                          const std::filesystem::path& base_directory);
std::vector<std::filesystem::path> plugin_paths_from(const ParameterSet& values,
                                                     const std::filesystem::path& base_directory);

}  // namespace furrow::runtime
