#pragma once
// Test-only helpers: a straight-line reference and a ready PluginContext for the sim.

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "furrow/reference/reference.hpp"
#include "furrow/runtime/parameters.hpp"
#include "furrow/runtime/plugin.hpp"

namespace furrow::sim::testing {

/// The tractor drives from (x0, y0) along a fixed heading at a fixed speed; the trailer is
/// aligned behind it at L^d + L^i.
class StraightLineReference final : public reference::Reference {
 public:
  StraightLineReference(double x0_m, double y0_m, double heading_rad, double speed_mps,
                        double duration_s = 1000.0, double trailer_distance_m = 2.4)
      : x0_m_(x0_m),
        y0_m_(y0_m),
        heading_rad_(heading_rad),
        speed_mps_(speed_mps),
        duration_s_(duration_s),
        trailer_distance_m_(trailer_distance_m) {}

  reference::ReferencePoint at(double time_s) const noexcept override {
    const bool after_end = time_s > duration_s_;
    const double t = std::clamp(time_s, 0.0, duration_s_);
    const double c = std::cos(heading_rad_);
    const double s = std::sin(heading_rad_);
    reference::ReferencePoint point;
    point.time_s = time_s;
    point.state(model::state::xt) = x0_m_ + speed_mps_ * t * c;
    point.state(model::state::yt) = y0_m_ + speed_mps_ * t * s;
    point.state(model::state::psit) = heading_rad_;
    point.state(model::state::xi) = point.state(model::state::xt) - trailer_distance_m_ * c;
    point.state(model::state::yi) = point.state(model::state::yt) - trailer_distance_m_ * s;
    point.state(model::state::psii) = heading_rad_;
    point.state(model::state::v) = after_end ? 0.0 : speed_mps_;
    return point;
  }
  double duration_s() const noexcept override { return duration_s_; }

 private:
  double x0_m_, y0_m_, heading_rad_, speed_mps_, duration_s_, trailer_distance_m_;
};

inline runtime::PluginContext make_context(const reference::Reference& reference,
                                           std::uint64_t seed = 7) {
  runtime::PluginContext context;
  context.instance_name = "hardware";
  context.seed = seed;
  context.reference = &reference;
  return context;
}

/// Parameters with every noise source off, so truth and measurement agree exactly.
inline runtime::ParameterSet noise_free_parameters() {
  runtime::ParameterSet parameters;
  for (const char* key :
       {"noise.position_m", "noise.speed_mps", "noise.tractor_steering_rad",
        "noise.trailer_steering_rad", "noise.hydrostat_pct", "noise.drawbar_angle_rad"}) {
    parameters.set(key, 0.0);
  }
  return parameters;
}

inline runtime::ParameterSet table(
    std::initializer_list<std::pair<const char*, runtime::ParameterValue>> entries) {
  runtime::ParameterSet set;
  for (const auto& [key, value] : entries) set.set(key, value);
  return set;
}

inline runtime::Command command(double delta_t_rad, double delta_i_rad, double hp_pct) {
  runtime::Command c;
  c.input << delta_t_rad, delta_i_rad, hp_pct;
  return c;
}

}  // namespace furrow::sim::testing
