#pragma once
// A time-based reference along a tractor path of straight and circular pieces joined end to end
// (continuous position and heading), driven at constant speed. The trailer follows as a towed
// rigid bar on the configured hitch layout (model::TowedBar), precomputed at construction by RK4
// piece by piece (never across a curvature jump) and read back by cubic Hermite interpolation.
// The field-rows reference is one; docs/reference.md.

#include <cstddef>
#include <vector>

#include "furrow/model/vehicle_constants.hpp"
#include "furrow/reference/reference.hpp"
#include "furrow/reference/result.hpp"

namespace furrow::reference {

/// Trailer samples are 16 bytes each; 5e6 of them (80 MB) cover 13.9 h at the default 10 ms step.
inline constexpr double kMaxTrailerSamples = 5e6;

/// One piece: its length along the path and its signed curvature (0 straight, > 0 left).
struct PathPiece {
  Segment segment = Segment::straight;
  double length_m = 0.0;
  double curvature_per_m = 0.0;
};

struct PathOptions {
  std::vector<PathPiece> pieces;
  double speed_mps = 1.0;
  double start_x_m = 0.0;  ///< Tractor pose at t = 0, the start of the first piece.
  double start_y_m = 0.0;
  double start_heading_rad = 0.0;
  double trailer_step_s = 0.01;  ///< Largest RK4 step of the precomputed trailer motion.
};

class PathReference final : public Reference {
 public:
  /// Validates options and constants (every curvature radius above the trailer's bar length);
  /// the message names the field and the violated bound.
  static Result<PathReference> create(const PathOptions& options,
                                      const model::VehicleConstants& constants);

  /// Before t = 0: the start point; after duration_s(): the end point with v = 0. Headings are
  /// continuous (not wrapped). O(log pieces), allocation-free.
  ReferencePoint at(double time_s) const noexcept override;
  double duration_s() const noexcept override { return duration_s_; }

  /// Signed tractor path curvature at `time_s`, 1/m; 0 outside [0, duration_s()].
  double curvature_at(double time_s) const noexcept;
  double length_m() const noexcept { return length_m_; }

 private:
  struct Piece {
    PathPiece shape;
    double start_m = 0.0;                            ///< Arc length from the start of the path.
    double x_m = 0.0, y_m = 0.0, heading_rad = 0.0;  ///< Pose at the piece's start.
    // Trailer samples of this piece: uniform step, first sample at the piece's start.
    std::size_t first_sample = 0;
    std::size_t steps = 0;
    double step_s = 0.0;
    double end_rate = 0.0;  ///< psi^i' at the end by this piece's curvature.
  };
  struct Pose {
    double x_m, y_m, heading_rad;
  };

  PathReference() = default;
  static Pose pose_in(const Piece& piece, double along_m) noexcept;
  std::size_t piece_index(double s_m) const noexcept;
  double trailer_yaw_rate(const Piece& piece, double along_m, double trailer_rad) const noexcept;
  void lay_out(const PathOptions& options);
  void integrate_trailer(double trailer_step_s);
  ReferencePoint point_at_clamped(double time_s) const noexcept;

  std::vector<Piece> pieces_;
  double speed_mps_ = 1.0;
  double hinge_ahead_m_ = 0.0, bar_length_m_ = 1.0;
  double length_m_ = 0.0, duration_s_ = 0.0;
  std::vector<double> trailer_yaw_;   ///< psi^i at every sample, rad.
  std::vector<double> trailer_rate_;  ///< psi^i' at every sample, rad/s.
};

}  // namespace furrow::reference
