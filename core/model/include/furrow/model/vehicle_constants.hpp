#pragma once
// Fixed physical constants of the tractor-trailer (paper Sec. II); defaults are the paper's.

namespace furrow::model {

struct VehicleConstants {
  double tractor_wheelbase_m = 1.4;          ///< L^t: front to rear wheels of the tractor.
  double trailer_length_m = 1.3;             ///< L^i: RJ^2 to the trailer's rear wheel.
  double hitch_offset_m = 1.1;               ///< L^d: tractor rear wheel to RJ^2.
  double speed_time_constant_s = 2.05;       ///< tau of the wheel-speed model.
  double hydrostat_gain_mps_per_pct = 0.016; ///< K: steady-state speed per % hydrostat.
};

}  // namespace furrow::model
