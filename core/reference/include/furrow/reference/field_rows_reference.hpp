#pragma once
// Parallel field rows joined by headland turns, as these vehicles drive a field: `rows` straight
// rows of `row_length_m`, `row_spacing_m` apart, the first from the start pose along its
// heading, each next one beside it (to the left when the first turn is left) in the opposite
// direction. A turn is a semicircle of radius spacing / 2 when the spacing is at least twice
// the minimum turn radius; otherwise a bulb (keyhole) turn of three arcs of the minimum radius:
// away from the next row by alpha, round by pi + 2 alpha, back by alpha. Rows are straight
// segments, turns curve segments; the trailer follows as in every PathReference.

#include <vector>

#include "furrow/model/vehicle_constants.hpp"
#include "furrow/reference/path_reference.hpp"
#include "furrow/reference/result.hpp"

namespace furrow::reference {

struct FieldRowsOptions {
  int rows = 4;
  double row_length_m = 30.0;
  double row_spacing_m = 8.0;  ///< Between the centre lines of neighbouring rows.
  double turn_radius_m = 4.0;  ///< The tightest radius a turn may use.
  double speed_mps = 1.0;
  double start_x_m = 0.0;  ///< Tractor pose at t = 0: the start of the first row.
  double start_y_m = 0.0;
  double start_heading_rad = 0.0;  ///< Direction of the first row.
  bool first_turn_left = true;     ///< The turns alternate from there.
};

enum class HeadlandTurn { semicircle, bulb };

/// Which turn the spacing allows.
HeadlandTurn headland_turn(const FieldRowsOptions& options) noexcept;

/// The pieces of the path; empty when an option is out of range (see make_field_rows).
std::vector<PathPiece> field_rows_pieces(const FieldRowsOptions& options);

/// Validates (rows >= 1, lengths and radius finite and > 0, spacing >= 0) and builds the
/// reference; the message names the option.
Result<PathReference> make_field_rows(const FieldRowsOptions& options,
                                      const model::VehicleConstants& constants);

}  // namespace furrow::reference
