#include "furrow/reference/field_rows_reference.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

namespace furrow::reference {

namespace {

constexpr double kPi = std::numbers::pi;

/// The three arcs of a bulb turn to a row `spacing_m` to the left (sign = 1) or right (-1).
/// Circles of radius r: C1 at (0, -r) (turning away), C3 at (0, w + r) (turning back) in the
/// row's frame, C2 tangent to both at distance 2r from each, beyond the headland.
void add_bulb(double spacing_m, double radius_m, double sign, std::vector<PathPiece>& pieces) {
  const double half_gap_m = 0.5 * spacing_m + radius_m;  // Half of |C1 C3|.
  const double beyond_m =
      std::sqrt(std::max(0.0, 4.0 * radius_m * radius_m - half_gap_m * half_gap_m));
  const double alpha_rad = std::atan2(beyond_m, half_gap_m);
  const double k = sign / radius_m;
  pieces.push_back({Segment::curve, radius_m * alpha_rad, -k});
  pieces.push_back({Segment::curve, radius_m * (kPi + 2.0 * alpha_rad), k});
  pieces.push_back({Segment::curve, radius_m * alpha_rad, -k});
}

std::string option_error(const FieldRowsOptions& o) {
  std::ostringstream message;
  auto positive = [&](const char* name, double value) {
    if (message.tellp() == 0 && !(std::isfinite(value) && value > 0.0)) {
      message << "FieldRowsOptions." << name << " must be a finite number > 0, got " << value;
    }
  };
  if (o.rows < 1) message << "FieldRowsOptions.rows must be >= 1, got " << o.rows;
  positive("row_length_m", o.row_length_m);
  positive("turn_radius_m", o.turn_radius_m);
  positive("speed_mps", o.speed_mps);
  if (message.tellp() == 0 && !(std::isfinite(o.row_spacing_m) && o.row_spacing_m >= 0.0)) {
    message << "FieldRowsOptions.row_spacing_m must be a finite number >= 0, got "
            << o.row_spacing_m;
  }
  return message.str();
}

}  // namespace

HeadlandTurn headland_turn(const FieldRowsOptions& options) noexcept {
  return options.row_spacing_m >= 2.0 * options.turn_radius_m ? HeadlandTurn::semicircle
                                                              : HeadlandTurn::bulb;
}

std::vector<PathPiece> field_rows_pieces(const FieldRowsOptions& options) {
  std::vector<PathPiece> pieces;
  if (!option_error(options).empty()) return pieces;
  double sign = options.first_turn_left ? 1.0 : -1.0;
  for (int row = 0; row < options.rows; ++row) {
    pieces.push_back({Segment::straight, options.row_length_m, 0.0});
    if (row + 1 == options.rows) break;
    if (headland_turn(options) == HeadlandTurn::semicircle) {
      const double radius_m = 0.5 * options.row_spacing_m;
      pieces.push_back({Segment::curve, kPi * radius_m, sign / radius_m});
    } else {
      add_bulb(options.row_spacing_m, options.turn_radius_m, sign, pieces);
    }
    sign = -sign;  // Back along the next row, the next turn goes the other way.
  }
  return pieces;
}

Result<PathReference> make_field_rows(const FieldRowsOptions& options,
                                      const model::VehicleConstants& constants) {
  if (std::string error = option_error(options); !error.empty()) {
    return Result<PathReference>::failure(std::move(error));
  }
  PathOptions path;
  path.pieces = field_rows_pieces(options);
  path.speed_mps = options.speed_mps;
  path.start_x_m = options.start_x_m;
  path.start_y_m = options.start_y_m;
  path.start_heading_rad = options.start_heading_rad;
  return PathReference::create(path, constants);
}

}  // namespace furrow::reference
