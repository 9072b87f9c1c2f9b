#include "furrow/runtime/reference_factory.hpp"

#include "furrow/reference/csv_reference.hpp"
#include "furrow/reference/field_rows_reference.hpp"
#include "furrow/reference/figure8_reference.hpp"

namespace furrow::runtime {

namespace {

std::unique_ptr<reference::Reference> make_field_rows_reference(
    const ReferenceSettings& settings, const model::VehicleConstants& vehicle, std::string& error) {
  reference::FieldRowsOptions options;
  options.rows = settings.rows;
  options.row_length_m = settings.row_length_m;
  options.row_spacing_m = settings.row_spacing_m;
  options.turn_radius_m = settings.turn_radius_m;
  options.speed_mps = settings.speed_mps;
  options.start_x_m = settings.start_x_m;
  options.start_y_m = settings.start_y_m;
  options.start_heading_rad = settings.start_heading_rad;
  options.first_turn_left = settings.first_turn_left;
  auto created = reference::make_field_rows(options, vehicle);
  if (!created) {
    error = created.error();
    return nullptr;
  }
  return std::make_unique<reference::PathReference>(std::move(created).value());
}

}  // namespace

std::unique_ptr<reference::Reference> make_reference(const ReferenceSettings& settings,
                                                     const model::VehicleConstants& vehicle,
                                                     std::string& error) {
  if (settings.type == "csv") {
    auto loaded = reference::CsvReference::load(settings.csv_path);
    if (!loaded) {
      error = loaded.error();
      return nullptr;
    }
    return std::make_unique<reference::CsvReference>(std::move(loaded).value());
  }
  if (settings.type == "field_rows") return make_field_rows_reference(settings, vehicle, error);
  reference::Figure8Options options;
  options.straight_length_m = settings.straight_length_m;
  options.curve_radius_m = settings.curve_radius_m;
  options.speed_mps = settings.speed_mps;
  options.laps = settings.laps;
  options.start_x_m = settings.start_x_m;
  options.start_y_m = settings.start_y_m;
  options.start_heading_rad = settings.start_heading_rad;
  options.first_turn = settings.first_turn_left ? reference::Turn::left : reference::Turn::right;
  auto created = reference::Figure8Reference::create(options, vehicle);
  if (!created) {
    error = created.error();
    return nullptr;
  }
  return std::make_unique<reference::Figure8Reference>(std::move(created).value());
}

}  // namespace furrow::runtime
