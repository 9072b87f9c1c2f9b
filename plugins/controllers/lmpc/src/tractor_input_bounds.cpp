#include "furrow/lmpc/tractor_input_bounds.hpp"

#include <algorithm>
#include <cmath>

namespace furrow::lmpc {

void set_tractor_input_bounds(LmpcQp& qp, const TractorBoundInputs& in,
                              const ActuatorModels& actuators, const ActuatorBounds& ranges,
                              const model::VehicleConstants& vehicle, double period_s) noexcept {
  const double kappa = in.traction.kappa;
  const double steer_step_rad = actuators.tractor_steering.rate_limit * period_s;
  const double hp_step_pct = actuators.hydrostat.rate_limit * period_s;
  const double hp_gain = in.traction.mu * vehicle.hydrostat_gain_mps_per_pct /
                         vehicle.speed_time_constant_s;  // c_0 per % of HP.
  const double max_tan = std::tan(kappa * ranges.max_tractor_steering_rad);
  const auto lateral_of = [&](double w, double steering_rad) {
    return w * w * std::tan(kappa * steering_rad) / vehicle.tractor_wheelbase_m;
  };

  // Stage 0: the exact images of what the actuators can reach within one period.
  const double w0 = in.ground_speed_mps;
  const double d = in.previous_steering_rad;
  const double dmax = ranges.max_tractor_steering_rad;
  const double c_lat = lateral_of(w0, d);
  const double lat_range = w0 * w0 * max_tan / vehicle.tractor_wheelbase_m;
  qp.set_input_bounds(0, 1, lateral_of(w0, std::max(d - steer_step_rad, -dmax)) - c_lat,
                      lateral_of(w0, std::min(d + steer_step_rad, dmax)) - c_lat, -lat_range,
                      lat_range);
  const double hp = in.previous_hydrostat_pct;
  const double c_lon = hp_gain * hp;
  const double lon_lower = hp_gain * ranges.min_hydrostat_pct;
  const double lon_upper = hp_gain * ranges.max_hydrostat_pct;
  qp.set_input_bounds(0, 0, hp_gain * std::max(hp - hp_step_pct, ranges.min_hydrostat_pct) - c_lon,
                      hp_gain * std::min(hp + hp_step_pct, ranges.max_hydrostat_pct) - c_lon,
                      lon_lower, lon_upper);

  const double lon_step = hp_gain * hp_step_pct;
  const double w_target = std::max(in.reference_speed_mps, w0);
  for (int k = 1; k < qp.horizon(); ++k) {
    const double w =
        w_target + (w0 - w_target) * std::exp(-k * period_s / vehicle.speed_time_constant_s);
    const double scale = w * w / vehicle.tractor_wheelbase_m;
    const double lat_step = scale * kappa * steer_step_rad;
    qp.set_input_bounds(k, 1, -lat_step, lat_step, -scale * max_tan, scale * max_tan);
    qp.set_input_bounds(k, 0, -lon_step, lon_step, lon_lower, lon_upper);
  }
}

}  // namespace furrow::lmpc
