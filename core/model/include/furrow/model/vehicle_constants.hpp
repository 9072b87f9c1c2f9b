#pragma once
// Fixed physical constants of the tractor-trailer (paper Sec. II); defaults are the paper's.

namespace furrow::model {

/// Where the trailer is hinged to the tractor (docs/model.md, "Hitch layouts").
enum class HitchLayout : int {
  /// The trailer body is hinged L^d ahead of the tractor's rear wheel and its steered wheel is
  /// L^i behind the hinge: the layout whose kinematics eq. (1) is (exactly, at constant
  /// trailer steering).
  forward = 0,
  /// RJ1 at the tractor's rear wheel, a passive drawbar of length L^d to the actuated joint
  /// RJ2, the trailer's wheel L^i behind RJ2. Eq. (1) is only an approximation of it.
  drawbar = 1,
};

struct VehicleConstants {
  double tractor_wheelbase_m = 1.4;           ///< L^t: front to rear wheels of the tractor.
  double trailer_length_m = 1.3;              ///< L^i: trailer hinge/joint to its wheel.
  double hitch_offset_m = 1.1;                ///< L^d: tractor rear wheel to the hinge/RJ^2.
  double speed_time_constant_s = 2.05;        ///< tau of the wheel-speed model.
  double hydrostat_gain_mps_per_pct = 0.016;  ///< K: steady-state speed per % hydrostat.
  HitchLayout hitch_layout = HitchLayout::forward;
};

}  // namespace furrow::model
