#include "furrow/reference/figure8_reference.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "furrow/model/hitch_geometry.hpp"

namespace furrow::reference {
namespace {

// Trailer samples are 16 bytes each; 5e6 of them (80 MB) cover 13.9 h at the default 10 ms step.
constexpr double kMaxTrailerSamples = 5e6;

std::string number(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

/// Empty when valid, else the first violated rule.
std::string validation_error(const Figure8Options& o, const model::VehicleConstants& c) {
  auto positive = [](const char* field, double value) -> std::string {
    if (std::isfinite(value) && value > 0.0) return {};
    return std::string("Figure8Options.") + field + " must be a finite number > 0, got " +
           number(value);
  };
  auto finite = [](const char* field, double value) -> std::string {
    if (std::isfinite(value)) return {};
    return std::string("Figure8Options.") + field + " must be finite, got " + number(value);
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
    return "Figure8Options.trailer_step_s must be <= 0.1, got " + number(o.trailer_step_s);
  }
  if (!(std::isfinite(c.hitch_offset_m) && c.hitch_offset_m >= 0.0 &&
        std::isfinite(c.trailer_length_m) && c.trailer_length_m >= 0.0 &&
        c.hitch_offset_m + c.trailer_length_m > 0.0)) {
    return "VehicleConstants.hitch_offset_m and trailer_length_m must be finite and >= 0 with a "
           "sum > 0, got " +
           number(c.hitch_offset_m) + " and " + number(c.trailer_length_m);
  }
  const double trailer_distance_m = model::towed_bar(c).bar_length_m;
  if (!(o.curve_radius_m > trailer_distance_m)) {
    return std::string("Figure8Options.curve_radius_m must exceed the trailer distance ") +
           (c.hitch_layout == model::HitchLayout::forward ? "L^i" : "L^d + L^i") + " = " +
           number(trailer_distance_m) +
           " m (a towed trailer cannot follow a tighter circle), got " + number(o.curve_radius_m);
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
        "Figure8Options: laps * lap duration / trailer_step_s = " + number(samples) +
        " trailer samples exceeds the limit of " + number(kMaxTrailerSamples) +
        "; use fewer laps or a larger trailer_step_s");
  }
  return Result<Figure8Reference>::success(Figure8Reference(options, geometry));
}

Figure8Reference::Figure8Reference(const Figure8Options& options,
                                   const model::VehicleConstants& constants)
    : Figure8Reference([&] {
        Result<Figure8Reference> built = create(options, constants);
        if (!built) throw std::invalid_argument(built.error());
        return std::move(built).value();
      }()) {}

Figure8Reference::Figure8Reference(const Figure8Options& options, const Figure8Geometry& geometry)
    : options_(options), geometry_(geometry), duration_s_(options.laps * geometry.lap_duration_s) {
  const double turn_sign = options.first_turn == Turn::left ? 1.0 : -1.0;
  const double curvature_per_m = turn_sign / options.curve_radius_m;
  const Segment kinds[4] = {Segment::straight, Segment::curve, Segment::straight, Segment::curve};
  const double lengths_m[4] = {options.straight_length_m, geometry.arc_length_m,
                               options.straight_length_m, geometry.arc_length_m};
  const double curvatures[4] = {0.0, curvature_per_m, 0.0, -curvature_per_m};

  double x_m = options.start_x_m;
  double y_m = options.start_y_m;
  double heading_rad = options.start_heading_rad;
  double start_m = 0.0;
  for (int k = 0; k < 4; ++k) {
    pieces_[k] = Piece{kinds[k], start_m, lengths_m[k], curvatures[k], x_m, y_m, heading_rad};
    // Advance the start pose exactly to the end of this piece.
    if (curvatures[k] == 0.0) {
      x_m += lengths_m[k] * std::cos(heading_rad);
      y_m += lengths_m[k] * std::sin(heading_rad);
    } else {
      const double end_heading_rad = heading_rad + curvatures[k] * lengths_m[k];
      x_m += (std::sin(end_heading_rad) - std::sin(heading_rad)) / curvatures[k];
      y_m -= (std::cos(end_heading_rad) - std::cos(heading_rad)) / curvatures[k];
      heading_rad = end_heading_rad;
    }
    start_m += lengths_m[k];
  }
  // Both arcs sweep the same angle in opposite senses, so the heading returns exactly; the last
  // piece's end is the start point again up to rounding (~1e-14 m), by the geometry above.
  integrate_trailer();
}

Figure8Reference::TractorPose Figure8Reference::pose_in_piece(const Piece& piece,
                                                              double along_m) noexcept {
  if (piece.curvature_per_m == 0.0) {
    return {piece.x_m + along_m * std::cos(piece.heading_rad),
            piece.y_m + along_m * std::sin(piece.heading_rad), piece.heading_rad, 0.0,
            piece.segment};
  }
  const double heading_rad = piece.heading_rad + piece.curvature_per_m * along_m;
  return {piece.x_m + (std::sin(heading_rad) - std::sin(piece.heading_rad)) / piece.curvature_per_m,
          piece.y_m - (std::cos(heading_rad) - std::cos(piece.heading_rad)) / piece.curvature_per_m,
          heading_rad, piece.curvature_per_m, piece.segment};
}

std::size_t Figure8Reference::span_index(double s_m) const noexcept {
  const double lap_length_m = geometry_.lap_length_m;
  const double lap = std::clamp(std::floor(s_m / lap_length_m), 0.0, options_.laps - 1.0);
  const double u_m = std::clamp(s_m - lap * lap_length_m, 0.0, lap_length_m);
  std::size_t k = 3;
  while (k > 0 && u_m < pieces_[k].start_m) --k;
  return static_cast<std::size_t>(lap) * 4 + k;
}

Figure8Reference::TractorPose Figure8Reference::tractor_pose(double s_m) const noexcept {
  const std::size_t index = span_index(s_m);
  const Piece& piece = pieces_[index % 4];
  const double lap_start_m = static_cast<double>(index / 4) * geometry_.lap_length_m;
  const double along_m = std::clamp(s_m - lap_start_m - piece.start_m, 0.0, piece.length_m);
  return pose_in_piece(piece, along_m);
}

double Figure8Reference::trailer_yaw_rate(const Piece& piece, double along_m,
                                          double trailer_heading_rad) const noexcept {
  // Towed rigid bar hinged on the tractor's axis, its wheel moving only along its own heading:
  // the hinge's velocity across the bar, v sin(a) + s v k cos(a), turns the bar (a tractrix
  // for a hinge at the rear wheel, s = 0).
  const TractorPose tractor = pose_in_piece(piece, along_m);
  const double articulation_rad = tractor.heading_rad - trailer_heading_rad;
  return options_.speed_mps *
         (std::sin(articulation_rad) +
          geometry_.trailer_hinge_ahead_m * tractor.curvature_per_m * std::cos(articulation_rad)) /
         geometry_.trailer_distance_m;
}

void Figure8Reference::integrate_trailer() {
  // One uniform grid per piece, evaluated with that piece's formulas only, so RK4 never steps
  // across a curvature jump.
  spans_.reserve(static_cast<std::size_t>(options_.laps) * 4);
  std::size_t total_steps = 0;
  for (int lap = 0; lap < options_.laps; ++lap) {
    for (std::size_t k = 0; k < pieces_.size(); ++k) {
      const Piece& piece = pieces_[k];
      TrailerSpan span;
      span.piece = k;
      span.first_sample = total_steps;
      span.start_s = (lap * geometry_.lap_length_m + piece.start_m) / options_.speed_mps;
      const double duration_s = piece.length_m / options_.speed_mps;
      span.steps = std::max<std::size_t>(
          1, static_cast<std::size_t>(std::ceil(duration_s / options_.trailer_step_s)));
      span.step_s = duration_s / static_cast<double>(span.steps);
      total_steps += span.steps;
      spans_.push_back(span);
    }
  }
  trailer_yaw_.resize(total_steps + 1);
  trailer_rate_.resize(total_steps + 1);

  // Aligned behind the tractor on the first straight.
  double psi_rad = options_.start_heading_rad;
  for (TrailerSpan& span : spans_) {
    const Piece& piece = pieces_[span.piece];
    const double h = span.step_s;
    const double step_m = options_.speed_mps * h;
    auto along = [&](double steps) { return std::min(steps * step_m, piece.length_m); };
    for (std::size_t j = 0; j < span.steps; ++j) {
      const double n = static_cast<double>(j);
      const double k1 = trailer_yaw_rate(piece, along(n), psi_rad);
      trailer_yaw_[span.first_sample + j] = psi_rad;
      trailer_rate_[span.first_sample + j] = k1;
      const double k2 = trailer_yaw_rate(piece, along(n + 0.5), psi_rad + 0.5 * h * k1);
      const double k3 = trailer_yaw_rate(piece, along(n + 0.5), psi_rad + 0.5 * h * k2);
      const double k4 = trailer_yaw_rate(piece, along(n + 1.0), psi_rad + h * k3);
      psi_rad += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    span.end_rate = trailer_yaw_rate(piece, piece.length_m, psi_rad);
  }
  trailer_yaw_[total_steps] = psi_rad;
  trailer_rate_[total_steps] = trailer_yaw_rate(pieces_[3], pieces_[3].length_m, psi_rad);
}

ReferencePoint Figure8Reference::point_at_clamped(double time_s) const noexcept {
  const double s_m = options_.speed_mps * time_s;
  const TractorPose tractor = tractor_pose(s_m);
  const TrailerSpan& span = spans_[span_index(s_m)];

  // Cubic Hermite on (psi, psi') samples: error ~ h^4 |psi''''| / 384, ~1e-13 rad at 10 ms.
  const double h = span.step_s;
  const double tau_s = std::clamp(time_s - span.start_s, 0.0, h * static_cast<double>(span.steps));
  const std::size_t j = std::min(static_cast<std::size_t>(tau_s / h), span.steps - 1);
  const double f = tau_s / h - static_cast<double>(j);
  const std::size_t a = span.first_sample + j;
  const double end_rate = j + 1 == span.steps ? span.end_rate : trailer_rate_[a + 1];
  const double f2 = f * f;
  const double f3 = f2 * f;
  const double psi_i = (2 * f3 - 3 * f2 + 1) * trailer_yaw_[a] +
                       (f3 - 2 * f2 + f) * h * trailer_rate_[a] +
                       (-2 * f3 + 3 * f2) * trailer_yaw_[a + 1] + (f3 - f2) * h * end_rate;

  ReferencePoint point;
  point.time_s = time_s;
  point.segment = tractor.segment;
  point.state(model::state::xt) = tractor.x_m;
  point.state(model::state::yt) = tractor.y_m;
  point.state(model::state::psit) = tractor.heading_rad;
  const double hinge_m = geometry_.trailer_hinge_ahead_m;
  point.state(model::state::xi) = tractor.x_m + hinge_m * std::cos(tractor.heading_rad) -
                                  geometry_.trailer_distance_m * std::cos(psi_i);
  point.state(model::state::yi) = tractor.y_m + hinge_m * std::sin(tractor.heading_rad) -
                                  geometry_.trailer_distance_m * std::sin(psi_i);
  point.state(model::state::psii) = psi_i;
  point.state(model::state::v) = options_.speed_mps;
  return point;
}

ReferencePoint Figure8Reference::at(double time_s) const noexcept {
  if (!(time_s >= 0.0)) {  // also NaN: the start point
    ReferencePoint point = point_at_clamped(0.0);
    point.time_s = time_s;
    return point;
  }
  if (time_s > duration_s_) {
    ReferencePoint point = point_at_clamped(duration_s_);
    point.time_s = time_s;
    point.state(model::state::v) = 0.0;
    return point;
  }
  return point_at_clamped(time_s);
}

double Figure8Reference::curvature_at(double time_s) const noexcept {
  if (!(time_s >= 0.0) || time_s > duration_s_) return 0.0;
  return tractor_pose(options_.speed_mps * time_s).curvature_per_m;
}

}  // namespace furrow::reference
