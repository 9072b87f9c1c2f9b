#pragma once
// Where the trailer's wheel (and its GNSS antenna) is, given the tractor's pose and the two
// articulation angles, for either hitch layout (docs/model.md, "Hitch layouts"). Shared by the
// simulator, the reference generator and any controller that reconstructs the trailer.

#include <Eigen/Core>
#include <cmath>

#include "furrow/model/vehicle_constants.hpp"

namespace furrow::model {

/// The trailer seen as one rigid bar when its steering is straight (delta^i = 0): hinged
/// `hinge_ahead_m` ahead of the tractor's rear wheel, its wheel `bar_length_m` behind the hinge.
struct TowedBar {
  double hinge_ahead_m = 0.0;
  double bar_length_m = 0.0;
};

inline TowedBar towed_bar(const VehicleConstants& c) noexcept {
  if (c.hitch_layout == HitchLayout::forward) return {c.hitch_offset_m, c.trailer_length_m};
  return {0.0, c.hitch_offset_m + c.trailer_length_m};
}

/// Trailer wheel position for the tractor's rear wheel at (x_m, y_m) with yaw psi_t_rad, the
/// angle beta at the hitch and the trailer steering delta^i (beta + delta^i = psi^t - psi^i).
inline Eigen::Vector2d trailer_wheel_m(double x_m, double y_m, double psi_t_rad, double beta_rad,
                                       double delta_i_rad, const VehicleConstants& c) noexcept {
  // forward: body yaw psi^t - beta, hinge ahead on the tractor's axis.
  // drawbar: drawbar yaw psi^t - beta from RJ1 = rear wheel, trailer yaw drawbar - delta^i.
  const double hinged_yaw_rad = psi_t_rad - beta_rad;
  if (c.hitch_layout == HitchLayout::forward) {
    return {x_m + c.hitch_offset_m * std::cos(psi_t_rad) -
                c.trailer_length_m * std::cos(hinged_yaw_rad),
            y_m + c.hitch_offset_m * std::sin(psi_t_rad) -
                c.trailer_length_m * std::sin(hinged_yaw_rad)};
  }
  const double trailer_yaw_rad = hinged_yaw_rad - delta_i_rad;
  return {x_m - c.hitch_offset_m * std::cos(hinged_yaw_rad) -
              c.trailer_length_m * std::cos(trailer_yaw_rad),
          y_m - c.hitch_offset_m * std::sin(hinged_yaw_rad) -
              c.trailer_length_m * std::sin(trailer_yaw_rad)};
}

}  // namespace furrow::model
