#include "furrow/reference/figure8_reference.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "furrow/model/hitch_geometry.hpp"
#include "number_text.hpp"

namespace furrow::reference {
namespace {

/// Empty when valid, else the first violated rule.
std::string validation_error(const Figure8Options& o, const model::VehicleConstants& c) {
  auto positive = [](const char* field, double value) -> std::string {
    if (std::isfinite(value) && value > 0.0) return {};
    return std::string("Figure8Options.") + field + " must be a finite number > 0, got " +
           number_text(value);
  };
  auto finite = [](const char* field, double value) -> std::string {
    if (std::isfinite(value)) return {};
    return std::string("Figure8Options.") + field + " must be finite, got " + number_text(value);
  };
  for (const std::string& error :
       {positive("straight_length_m", o.straight_length_m),
        positive("curve_radius_m", o.curve_radius_m), positive("speed_mps", o.speed_mps),
        finite("start_x_m", o.start_x_m), finite("start_y_m", o.start_y_m),
        finite("start_heading_rad", o.start_heading_rad),
        positive("trailer_step_s", o.trailer_step_s)}) {
    if (!error.empty()) return error;
  }
  if (o.laps < 1) return "Figure8Options.laps must be >= 1, got " + std::to_string(o.laps);
  if (o.first_turn != Turn::left && o.first_turn != Turn::right) {
    return "Figure8Options.first_turn must be left or right";
  }
  if (o.trailer_step_s > 0.1) {
    return "Figure8Options.trailer_step_s must be <= 0.1, got " + number_text(o.trailer_step_s);
  }
  if (!(std::isfinite(c.hitch_offset_m) && c.hitch_offset_m >= 0.0 &&
        std::isfinite(c.trailer_length_m) && c.trailer_length_m >= 0.0 &&
        c.hitch_offset_m + c.trailer_length_m > 0.0)) {
    return "VehicleConstants.hitch_offset_m and trailer_length_m must be finite and >= 0 with a "
           "sum > 0, got " +
           number_text(c.hitch_offset_m) + " and " + number_text(c.trailer_length_m);
  }
  const double trailer_distance_m = model::towed_bar(c).bar_length_m;
  if (!(o.curve_radius_m > trailer_distance_m)) {
    return std::string("Figure8Options.curve_radius_m must exceed the trailer distance ") +
           (c.hitch_layout == model::HitchLayout::forward ? "L^i" : "L^d + L^i") + " = " +
           number_text(trailer_distance_m) +
           " m (a towed trailer cannot follow a tighter circle), got " +
           number_text(o.curve_radius_m);
  }
  return {};
}

Figure8Geometry derive_geometry(const Figure8Options& o, const model::VehicleConstants& c) {
  // Circles of radius R centred at +-d on the axis; a line through the crossing at angle theta is
  // tangent to both when d sin(theta) = R, and its tangent points are d cos(theta) = L / 2 from
  // the crossing.
  Figure8Geometry g;
  const double half_straight_m = 0.5 * o.straight_length_m;
  g.centre_offset_m = std::hypot(half_straight_m, o.curve_radius_m);
  g.crossing_angle_rad = std::atan2(o.curve_radius_m, half_straight_m);
  g.arc_sweep_rad = std::numbers::pi + 2.0 * g.crossing_angle_rad;
  g.arc_length_m = o.curve_radius_m * g.arc_sweep_rad;
  g.lap_length_m = 2.0 * o.straight_length_m + 2.0 * g.arc_length_m;
  g.lap_duration_s = g.lap_length_m / o.speed_mps;
  const model::TowedBar bar = model::towed_bar(c);
  g.trailer_hinge_ahead_m = bar.hinge_ahead_m;
  g.trailer_distance_m = bar.bar_length_m;
  return g;
}

}  // namespace

Result<Figure8Reference> Figure8Reference::create(const Figure8Options& options,
                                                  const model::VehicleConstants& constants) {
  if (std::string error = validation_error(options, constants); !error.empty()) {
    return Result<Figure8Reference>::failure(std::move(error));
  }
  const Figure8Geometry geometry = derive_geometry(options, constants);
  const double samples = options.laps * geometry.lap_duration_s / options.trailer_step_s;
  if (samples > kMaxTrailerSamples) {
    return Result<Figure8Reference>::failure(
        "Figure8Options: laps * lap duration / trailer_step_s = " + number_text(samples) +
        " trailer samples exceeds the limit of " + number_text(kMaxTrailerSamples) +
        "; use fewer laps or a larger trailer_step_s");
  }
  const double turn_sign = options.first_turn == Turn::left ? 1.0 : -1.0;
  const double curvature_per_m = turn_sign / options.curve_radius_m;
  PathOptions path;
  for (int lap = 0; lap < options.laps; ++lap) {
    path.pieces.push_back({Segment::straight, options.straight_length_m, 0.0});
    path.pieces.push_back({Segment::curve, geometry.arc_length_m, curvature_per_m});
    path.pieces.push_back({Segment::straight, options.straight_length_m, 0.0});
    path.pieces.push_back({Segment::curve, geometry.arc_length_m, -curvature_per_m});
  }
  path.speed_mps = options.speed_mps;
  path.start_x_m = options.start_x_m;
  path.start_y_m = options.start_y_m;
  path.start_heading_rad = options.start_heading_rad;
  path.trailer_step_s = options.trailer_step_s;
  auto built = PathReference::create(path, constants);
  if (!built) return Result<Figure8Reference>::failure(built.error());
  return Result<Figure8Reference>::success(
      Figure8Reference(options, geometry, std::move(built).value()));
}

Figure8Reference::Figure8Reference(const Figure8Options& options,
                                   const model::VehicleConstants& constants)
    : Figure8Reference([&] {
        Result<Figure8Reference> built = create(options, constants);
        if (!built) throw std::invalid_argument(built.error());
        return std::move(built).value();
      }()) {}

Figure8Reference::Figure8Reference(const Figure8Options& options, const Figure8Geometry& geometry,
                                   PathReference path)
    : options_(options), geometry_(geometry), path_(std::move(path)) {}

}  // namespace furrow::reference
