#pragma once
// The tractor's actuators as bounds of the LMPC's QP. In the heading frame (axis 0 along the
// tractor, axis 1 across) the commanded virtual input is exactly
//   c_0 = mu K HP / tau              (the hydrostat's channel),
//   c_1 = w^2 tan(kappa delta^t) / L^t  (the steering's, w = mu v),
// so the steering's and the hydrostat's ranges and rate limits are boxes on c and on its change
// du. Stage 0 gets the exact images of [delta_prev - R T, delta_prev + R T] and of the range at
// the current speed; the later stages the linearised rate bound w_k^2 kappa R T / L^t (tan grows
// at least as fast as its argument, so it never allows more than R T) and the range at the
// planning speed w_k, which rises from w towards the reference speed with the speed model's tau
// and never falls below w (a shrinking range with a rate bound could leave no feasible input).

#include "furrow/lmpc/input_transform.hpp"
#include "furrow/lmpc/lmpc_qp.hpp"
#include "furrow/lmpc/lmpc_settings.hpp"
#include "furrow/model/vehicle_constants.hpp"

namespace furrow::lmpc {

/// What the bounds depend on at this tick.
struct TractorBoundInputs {
  double ground_speed_mps = 0.0;     ///< w = mu v now (floored by the caller away from 0).
  double reference_speed_mps = 0.0;  ///< Where the planning speed heads.
  double previous_steering_rad = 0.0;
  double previous_hydrostat_pct = 0.0;
  Traction traction{};
};

/// Sets every stage's rate and range bounds of the QP's tractor axes (0: along, 1: across).
void set_tractor_input_bounds(LmpcQp& qp, const TractorBoundInputs& inputs,
                              const ActuatorModels& actuators, const ActuatorBounds& ranges,
                              const model::VehicleConstants& vehicle, double period_s) noexcept;

}  // namespace furrow::lmpc
