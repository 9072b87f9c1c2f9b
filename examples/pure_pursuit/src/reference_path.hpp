#pragma once
// Geometric queries on a time-based reference, for one body (tractor or trailer).
//
// A Furrow reference is a function of time. A path follower also needs it as a curve: the
// point closest to the vehicle, a point some metres further on, the curvature there. These
// queries sample the reference in a bounded window around a time, so they never allocate,
// always finish in a fixed number of steps, and cannot jump to a far part of a self-crossing
// path (the two lobes of a figure-8).

#include <Eigen/Core>

#include "furrow/reference/reference.hpp"

namespace pure_pursuit {

/// Which entries of the model's state vector hold a body's position and yaw.
struct Body {
  int x;
  int y;
  int yaw;
};

inline constexpr Body kTractor{furrow::model::state::xt, furrow::model::state::yt,
                               furrow::model::state::psit};
inline constexpr Body kTrailer{furrow::model::state::xi, furrow::model::state::yi,
                               furrow::model::state::psii};

/// A point on the reference path.
struct PathPoint {
  double time_s = 0.0;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double yaw_rad = 0.0;
};

/// Signed lateral offset of `position` from the path at `point`, m; positive to the left.
double cross_track_m(const PathPoint& point, const Eigen::Vector2d& position) noexcept;

/// Offset of `position` behind `point` along the path's direction at `point`, m; positive
/// when `position` lags behind it.
double along_track_lag_m(const PathPoint& point, const Eigen::Vector2d& position) noexcept;

/// Angle wrapped to [-pi, pi].
double wrap_angle_rad(double angle_rad) noexcept;

class ReferencePath {
 public:
  /// Queries look at most `window_s` before and after their start time, sampling every
  /// `step_s` (both > 0, checked by the caller's schema).
  ReferencePath(Body body, double window_s, double step_s) noexcept;

  PathPoint at(const furrow::reference::Reference& reference, double time_s) const noexcept;

  /// The reference point closest to `position` with time in around_time_s +- window, refined
  /// between samples by projecting onto the chord.
  PathPoint closest(const furrow::reference::Reference& reference, const Eigen::Vector2d& position,
                    double around_time_s) const noexcept;

  /// The first point after `from_time_s` at least `distance_m` away from `position`,
  /// interpolated between samples; the last point of the window when none is that far.
  Eigen::Vector2d lookahead(const furrow::reference::Reference& reference,
                            const Eigen::Vector2d& position, double from_time_s,
                            double distance_m) const noexcept;

 private:
  Body body_;
  double step_s_;
  int steps_;  ///< Samples per side of the window.
};

}  // namespace pure_pursuit
