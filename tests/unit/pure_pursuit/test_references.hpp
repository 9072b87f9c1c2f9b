#pragma once
// Analytic references for the pure pursuit tests: a straight line and a circle, each with the
// trailer reference of a towed rigid body (drawbar + trailer, L^d + L^i long, hitched at the
// tractor's rear wheel), as the figure-8 reference defines it.

#include <cmath>

#include "furrow/model/vehicle_constants.hpp"
#include "furrow/reference/reference.hpp"

namespace pure_pursuit::testing {

namespace fm = furrow::model;

/// Along the x axis from the origin at speed_mps; the trailer runs D = L^d + L^i behind.
class StraightReference final : public furrow::reference::Reference {
 public:
  StraightReference(double speed_mps, double duration_s, const fm::VehicleConstants& c)
      : speed_mps_(speed_mps),
        duration_s_(duration_s),
        trailer_distance_m_(c.hitch_offset_m + c.trailer_length_m) {}

  furrow::reference::ReferencePoint at(double time_s) const noexcept override {
    const double t = std::clamp(time_s, 0.0, duration_s_);
    furrow::reference::ReferencePoint point;
    point.time_s = time_s;
    point.state(fm::state::xt) = speed_mps_ * t;
    point.state(fm::state::xi) = speed_mps_ * t - trailer_distance_m_;
    point.state(fm::state::v) = time_s > duration_s_ ? 0.0 : speed_mps_;
    return point;
  }
  double duration_s() const noexcept override { return duration_s_; }

 private:
  double speed_mps_;
  double duration_s_;
  double trailer_distance_m_;
};

/// Counter-clockwise circle of radius_m centred at (0, radius_m), from the origin heading +x.
/// The towed trailer's wheel runs on the concentric circle of radius sqrt(R^2 - D^2), its
/// heading tangent there, so the link to the hitch is tangent too: gamma = asin(D / R) behind.
class CircleReference final : public furrow::reference::Reference {
 public:
  CircleReference(double radius_m, double speed_mps, double duration_s,
                  const fm::VehicleConstants& c)
      : radius_m_(radius_m), speed_mps_(speed_mps), duration_s_(duration_s) {
    const double d = c.hitch_offset_m + c.trailer_length_m;
    trailer_radius_m_ = std::sqrt(radius_m * radius_m - d * d);
    trailer_lag_rad_ = std::asin(d / radius_m);
  }

  furrow::reference::ReferencePoint at(double time_s) const noexcept override {
    const double t = std::clamp(time_s, 0.0, duration_s_);
    const double angle_rad = speed_mps_ * t / radius_m_;
    const double trailer_angle_rad = angle_rad - trailer_lag_rad_;
    furrow::reference::ReferencePoint point;
    point.time_s = time_s;
    point.segment = furrow::reference::Segment::curve;
    point.state(fm::state::xt) = radius_m_ * std::sin(angle_rad);
    point.state(fm::state::yt) = radius_m_ - radius_m_ * std::cos(angle_rad);
    point.state(fm::state::psit) = angle_rad;
    point.state(fm::state::xi) = trailer_radius_m_ * std::sin(trailer_angle_rad);
    point.state(fm::state::yi) = radius_m_ - trailer_radius_m_ * std::cos(trailer_angle_rad);
    point.state(fm::state::psii) = trailer_angle_rad;
    point.state(fm::state::v) = time_s > duration_s_ ? 0.0 : speed_mps_;
    return point;
  }
  double duration_s() const noexcept override { return duration_s_; }

 private:
  double radius_m_;
  double speed_mps_;
  double duration_s_;
  double trailer_radius_m_ = 0.0;
  double trailer_lag_rad_ = 0.0;
};

}  // namespace pure_pursuit::testing
