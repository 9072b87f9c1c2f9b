#include "reference_path.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace pure_pursuit {

namespace {
Eigen::Vector2d tangent(double yaw_rad) noexcept {
  return {std::cos(yaw_rad), std::sin(yaw_rad)};
}
}  // namespace

double cross_track_m(const PathPoint& point, const Eigen::Vector2d& position) noexcept {
  const Eigen::Vector2d offset = position - point.position;
  const Eigen::Vector2d t = tangent(point.yaw_rad);
  return t.x() * offset.y() - t.y() * offset.x();
}

double along_track_lag_m(const PathPoint& point, const Eigen::Vector2d& position) noexcept {
  return tangent(point.yaw_rad).dot(point.position - position);
}

double wrap_angle_rad(double angle_rad) noexcept {
  return std::remainder(angle_rad, 2.0 * std::numbers::pi);
}

ReferencePath::ReferencePath(Body body, double window_s, double step_s) noexcept
    : body_(body),
      step_s_(step_s),
      steps_(std::max(1, static_cast<int>(std::ceil(window_s / step_s)))) {}

PathPoint ReferencePath::at(const furrow::reference::Reference& reference,
                            double time_s) const noexcept {
  const furrow::reference::ReferencePoint sample = reference.at(time_s);
  return {time_s, {sample.state(body_.x), sample.state(body_.y)}, sample.state(body_.yaw)};
}

PathPoint ReferencePath::closest(const furrow::reference::Reference& reference,
                                 const Eigen::Vector2d& position,
                                 double around_time_s) const noexcept {
  // Coarse pass over the samples of the window.
  double best_time_s = around_time_s;
  double best_distance_sq = (at(reference, around_time_s).position - position).squaredNorm();
  for (int k = -steps_; k <= steps_; ++k) {
    const double time_s = around_time_s + k * step_s_;
    const double distance_sq = (at(reference, time_s).position - position).squaredNorm();
    if (distance_sq < best_distance_sq) {
      best_distance_sq = distance_sq;
      best_time_s = time_s;
    }
  }
  // Fine pass: project onto the chords to both neighbours; keep the closer foot point.
  PathPoint best = at(reference, best_time_s);
  for (const double neighbour_s : {best_time_s - step_s_, best_time_s + step_s_}) {
    const Eigen::Vector2d a = at(reference, best_time_s).position;
    const Eigen::Vector2d chord = at(reference, neighbour_s).position - a;
    const double length_sq = chord.squaredNorm();
    if (length_sq < 1e-12) continue;
    const double fraction = std::clamp(chord.dot(position - a) / length_sq, 0.0, 1.0);
    const double distance_sq = (a + fraction * chord - position).squaredNorm();
    if (distance_sq < best_distance_sq) {
      best_distance_sq = distance_sq;
      best = at(reference, best_time_s + fraction * (neighbour_s - best_time_s));
    }
  }
  return best;
}

Eigen::Vector2d ReferencePath::lookahead(const furrow::reference::Reference& reference,
                                         const Eigen::Vector2d& position, double from_time_s,
                                         double distance_m) const noexcept {
  Eigen::Vector2d previous = at(reference, from_time_s).position;
  double previous_distance_m = (previous - position).norm();
  if (previous_distance_m >= distance_m) return previous;
  for (int k = 1; k <= steps_; ++k) {
    const Eigen::Vector2d next = at(reference, from_time_s + k * step_s_).position;
    const double next_distance_m = (next - position).norm();
    if (next_distance_m >= distance_m) {
      // Distance grows monotonically across one short step; interpolate linearly.
      const double fraction =
          (distance_m - previous_distance_m) / (next_distance_m - previous_distance_m);
      return previous + fraction * (next - previous);
    }
    previous = next;
    previous_distance_m = next_distance_m;
  }
  return previous;
}

}  // namespace pure_pursuit
