#pragma once
// The paper's time-based 8-shaped reference (Sec. V): two straights crossing in the middle, joined
// tangentially by two circular arcs, driven by the tractor at constant speed: a PathReference of
// 4 pieces per lap, whose trailer follows as a towed rigid body, precomputed at construction.

#include <cstdint>
#include <string>

#include "furrow/model/vehicle_constants.hpp"
#include "furrow/reference/path_reference.hpp"
#include "furrow/reference/reference.hpp"
#include "furrow/reference/result.hpp"

namespace furrow::reference {

enum class Turn : std::uint8_t { left = 0, right = 1 };

struct Figure8Options {
  double straight_length_m = 20.0;  ///< L: each straight, from tangent point to tangent point.
  double curve_radius_m = 6.0;      ///< R: radius of both arcs; must exceed L^d + L^i.
  double speed_mps = 1.0;           ///< Tractor speed, from t = 0 to the end of the last lap.
  int laps = 1;                     ///< Full figures driven; the reference then stops.
  double start_x_m = 0.0;           ///< Tractor position at t = 0: start of the first straight.
  double start_y_m = 0.0;
  double start_heading_rad = 0.0;  ///< Direction of the first straight.
  Turn first_turn = Turn::left;    ///< Direction of the first arc; the second turns the other way.
  double trailer_step_s = 0.01;    ///< Largest RK4 step of the precomputed trailer motion.
};

/// Quantities derived from the options (all in the figure's own terms).
struct Figure8Geometry {
  double centre_offset_m = 0.0;     ///< d: distance of each circle's centre from the crossing.
  double crossing_angle_rad = 0.0;  ///< theta = atan(2R / L): each straight's angle to the axis.
  double arc_sweep_rad = 0.0;       ///< pi + 2 theta: heading change along one arc.
  double arc_length_m = 0.0;        ///< R (pi + 2 theta).
  double lap_length_m = 0.0;        ///< 2 L + 2 R (pi + 2 theta).
  double lap_duration_s = 0.0;      ///< lap_length_m / speed_mps.
  double trailer_hinge_ahead_m =
      0.0;                          ///< Hinge ahead of the tractor's rear wheel (model::TowedBar).
  double trailer_distance_m = 0.0;  ///< Hinge to trailer wheel (model::TowedBar).
};

class Figure8Reference final : public Reference {
 public:
  /// Validates options and constants; the message names the field and the violated bound.
  static Result<Figure8Reference> create(const Figure8Options& options,
                                         const model::VehicleConstants& constants);
  /// Same as create(); throws std::invalid_argument with create()'s message on invalid input.
  Figure8Reference(const Figure8Options& options, const model::VehicleConstants& constants);

  /// State (x^t, y^t, psi^t, x^i, y^i, psi^i, v) at `time_s`; headings are continuous (not
  /// wrapped). Before t = 0: the start point; after duration_s(): the end point with v = 0.
  /// time_s of the result is the requested time. O(log laps), allocation-free.
  ReferencePoint at(double time_s) const noexcept override { return path_.at(time_s); }
  /// laps * lap_duration_s.
  double duration_s() const noexcept override { return path_.duration_s(); }

  /// Signed path curvature of the tractor at `time_s`, 1/m (positive turning left); 0 outside
  /// [0, duration_s()].
  double curvature_at(double time_s) const noexcept { return path_.curvature_at(time_s); }

  const Figure8Options& options() const noexcept { return options_; }
  const Figure8Geometry& geometry() const noexcept { return geometry_; }

 private:
  Figure8Reference(const Figure8Options& options, const Figure8Geometry& geometry,
                   PathReference path);

  Figure8Options options_;
  Figure8Geometry geometry_;
  PathReference path_;
};

}  // namespace furrow::reference
