#include "reference_assembly.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <string>
#include <string_view>

#include "config_override.hpp"
#include "config_text.hpp"
#include "furrow/runtime/reference_factory.hpp"

namespace furrow::runtime {

namespace {

/// The [reference] keys only a generated (figure8 or field_rows) reference reads.
constexpr std::array<std::string_view, 12> kGeneratedOnlyKeys = {
    "straight_length_m", "curve_radius_m",    "laps",       "speed_mps", "start_x_m",
    "start_y_m",         "start_heading_rad", "first_turn", "rows",      "row_length_m",
    "row_spacing_m",     "turn_radius_m"};

/// 0 for --set, 1 for the main file, 2.. down its scenario chain: a lower layer overrides a
/// higher one.
std::size_t layer_of(const ConfigDocument& document, const SourceLocation& where) {
  if (where.file == config_detail::kCommandLine) return 0;
  const auto& files = document.files();
  const auto found = std::find(files.begin(), files.end(), where.file);
  return found == files.end() ? files.size() + 1
                              : static_cast<std::size_t>(found - files.begin()) + 1;
}

/// A key the chosen type ignores is refused when it is written at the layer that chose the
/// type or above it; a scenario's figure-8 keys under a config that switches to a CSV are not
/// the user's mistake. `path` is refused for a generated reference wherever it is written.
void check_unused_keys(const ConfigDocument& document, const ReferenceSettings& settings,
                       std::vector<ConfigError>& errors) {
  const std::size_t type_layer = layer_of(document, document.location_of("reference.type"));
  if (settings.type == "csv") {
    for (std::string_view key : kGeneratedOnlyKeys) {
      const std::string dotted = "reference." + std::string(key);
      if (!document.contains(dotted)) continue;
      const SourceLocation where = document.location_of(dotted);
      if (layer_of(document, where) > type_layer) continue;
      errors.push_back({where, dotted,
                        "not used by a CSV reference (type = \"csv\" takes its poses and speeds "
                        "from the file); remove it"});
    }
  } else if (document.contains("reference.path") &&
             !document.string_at("reference.path").value_or("").empty()) {
    errors.push_back({document.location_of("reference.path"), "reference.path",
                      "only a CSV reference reads a path (type = \"" + settings.type +
                          "\"); set type = \"csv\" or remove it"});
  }
}

/// A generated reference's curves must be drivable: the tractor's tightest circle has radius
/// L^t / tan(tractor_steer_limit_rad).
void check_curve_radius(const ConfigDocument& document, const ReferenceSettings& settings,
                        const model::VehicleConstants& vehicle, const EnvelopeSettings& steering,
                        std::vector<ConfigError>& errors) {
  if (settings.type == "csv") return;
  const double minimum_m = vehicle.tractor_wheelbase_m / std::tan(steering.tractor_steer_limit_rad);
  const bool figure8 = settings.type == "figure8";
  const double radius_m = figure8 ? settings.curve_radius_m : settings.turn_radius_m;
  if (radius_m >= minimum_m) return;
  const std::string key = figure8 ? "reference.curve_radius_m" : "reference.turn_radius_m";
  // Shown rounded up to the millimetre: a radius of that size is accepted.
  const double shown_m = std::ceil(minimum_m * 1000.0) / 1000.0;
  errors.push_back({document.location_of(document.contains(key) ? key : "reference"), key,
                    config_detail::number_text(radius_m) +
                        " m is tighter than the tractor can steer: its minimum turn radius "
                        "vehicle.tractor_wheelbase_m / tan(vehicle.tractor_steer_limit_rad) is " +
                        config_detail::number_text(shown_m) + " m"});
}

/// The [reference] key a generated reference's error is about: its messages start with
/// "Figure8Options.<key>" or "FieldRowsOptions.<key>", and the keys share the options' names.
std::string builder_key(const std::string& error) {
  for (std::string_view prefix : {"Figure8Options.", "FieldRowsOptions."}) {
    if (error.rfind(prefix, 0) != 0) continue;
    const std::size_t end = error.find(' ', prefix.size());
    return "reference." + error.substr(prefix.size(), end - prefix.size());
  }
  return "reference.type";
}

}  // namespace

std::unique_ptr<const reference::Reference> assemble_reference(
    const ConfigDocument& document, const ReferenceSettings& settings,
    const model::VehicleConstants& vehicle, const EnvelopeSettings& steering,
    std::vector<ConfigError>& errors) {
  const std::size_t errors_before = errors.size();
  check_unused_keys(document, settings, errors);
  check_curve_radius(document, settings, vehicle, steering, errors);
  if (errors.size() != errors_before) return nullptr;
  if (settings.type == "csv") {
    // Opening a FIFO or a device would block or read forever; only a file is a reference.
    std::error_code failure;
    const auto status = std::filesystem::status(settings.csv_path, failure);
    if (!std::filesystem::is_regular_file(status)) {
      errors.push_back(
          {document.location_of("reference.path"), "reference.path",
           "'" + settings.csv_path.string() +
               (std::filesystem::exists(status) ? "' is not a regular file" : "' does not exist") +
               " (relative paths are taken from the directory of the file that "
               "sets them)"});
      return nullptr;
    }
  }
  std::string error;
  std::unique_ptr<reference::Reference> built = make_reference(settings, vehicle, error);
  if (built) return built;
  // A CSV's own errors start with the CSV's file:line:col; the config's place is the path.
  const std::string key = settings.type == "csv" ? "reference.path" : builder_key(error);
  errors.push_back({document.location_of(document.contains(key) ? key : "reference"), key, error});
  return nullptr;
}

}  // namespace furrow::runtime
