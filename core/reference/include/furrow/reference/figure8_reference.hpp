#pragma once
// The paper's time-based 8-shaped reference (Sec. V): two straights crossing in the middle, joined
// tangentially by two circular arcs, driven by the tractor at constant speed. The trailer follows
// as a towed rigid body, precomputed at construction.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "furrow/model/vehicle_constants.hpp"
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
  /// time_s of the result is the requested time. O(1), allocation-free.
  ReferencePoint at(double time_s) const noexcept override;
  /// laps * lap_duration_s.
  double duration_s() const noexcept override { return duration_s_; }

  /// Signed path curvature of the tractor at `time_s`, 1/m (positive turning left); 0 outside
  /// [0, duration_s()].
  double curvature_at(double time_s) const noexcept;

  const Figure8Options& options() const noexcept { return options_; }
  const Figure8Geometry& geometry() const noexcept { return geometry_; }

 private:
  /// One of the four pieces of a lap, in the order straight, arc, straight, arc.
  struct Piece {
    Segment segment = Segment::straight;
    double start_m = 0.0;  ///< Arc length from the start of the lap.
    double length_m = 0.0;
    double curvature_per_m = 0.0;
    double x_m = 0.0;  ///< Tractor pose at the start of the piece.
    double y_m = 0.0;
    double heading_rad = 0.0;
  };
  /// Trailer samples of one piece of one lap: uniform step, first sample at the piece's start.
  struct TrailerSpan {
    std::size_t piece = 0;  ///< Index into pieces_.
    std::size_t first_sample = 0;
    std::size_t steps = 0;
    double start_s = 0.0;
    double step_s = 0.0;
    /// Yaw rate at the span's end by its own piece: with a forward hinge the rate jumps with
    /// the curvature, so the next span's first sample is not this span's end.
    double end_rate = 0.0;
  };
  struct TractorPose {
    double x_m, y_m, heading_rad, curvature_per_m;
    Segment segment;
  };

  Figure8Reference(const Figure8Options& options, const Figure8Geometry& geometry);
  /// Pose `along_m` into `piece`.
  static TractorPose pose_in_piece(const Piece& piece, double along_m) noexcept;
  /// Index into spans_ of the piece at arc length `s_m`, clamped to [0, laps * lap_length].
  std::size_t span_index(double s_m) const noexcept;
  /// Pose at arc length `s_m`, clamped to [0, laps * lap_length].
  TractorPose tractor_pose(double s_m) const noexcept;
  /// Tractrix rate of the trailer heading when the tractor is `along_m` into `piece`.
  double trailer_yaw_rate(const Piece& piece, double along_m,
                          double trailer_heading_rad) const noexcept;
  void integrate_trailer();
  ReferencePoint point_at_clamped(double time_s) const noexcept;

  Figure8Options options_;
  Figure8Geometry geometry_;
  double duration_s_ = 0.0;
  std::array<Piece, 4> pieces_{};
  std::vector<TrailerSpan> spans_;    ///< laps * 4, in time order.
  std::vector<double> trailer_yaw_;   ///< psi^i at every sample, rad.
  std::vector<double> trailer_rate_;  ///< psi^i' at every sample, rad/s (for Hermite).
};

}  // namespace furrow::reference
