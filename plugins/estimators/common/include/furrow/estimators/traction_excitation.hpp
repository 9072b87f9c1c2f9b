#pragma once
// How strongly the recent data excite each estimated quantity, e in [0, 1]: the rule both
// estimators use to forget (add process noise to) only what their data can re-learn. The NMHE
// applies it to its arrival cost (docs/nmhe.md "Arrival cost"), the EKF to the random walk of
// its traction states (docs/ekf.md "Traction"). With g = 1 while the data hold GNSS fixes (else
// 0) and the ground speed s = mu v:
//   positions  g                                          (the fixes re-measure them)
//   headings   g min(1, (s / s_ref)^2)                    (the track shows them only while moving)
//   mu         g min(1, (s / s_ref)^2)
//   kappa      g min(1, (s |delta^t| / L^t / r_ref)^2)    (yaw rate per unit kappa)
//   eta        g min(1, (s |delta^i| / L^i / r_ref)^2)
// where delta^t, delta^i are the sustained (mean) steering angles of the data: the zero-mean
// corrections of a straight carry the actuators' model error more than kappa or eta. Squares,
// because the information a sample carries grows with the square of the output's sensitivity.

#include "furrow/model/vehicle_constants.hpp"

namespace furrow::estimators {

struct Excitation {
  double position = 1.0;
  double heading = 1.0;
  double mu = 1.0;
  double kappa = 1.0;
  double eta = 1.0;
};

class TractionExcitation {
 public:
  /// speed_reference_mps (s_ref) and yaw_rate_reference_rad_per_s (r_ref) > 0: the ground speed
  /// and the yaw rate per unit traction from which the data excite fully.
  TractionExcitation(double speed_reference_mps, double yaw_rate_reference_rad_per_s,
                     const model::VehicleConstants& vehicle) noexcept;

  /// The excitation of data at ground speed `ground_mps` (mu v, clamped at 0) under the mean
  /// steering `delta_t_rad`, `delta_i_rad`, with or without GNSS fixes.
  Excitation of(double ground_mps, double delta_t_rad, double delta_i_rad,
                bool gnss) const noexcept;

  /// hold + e (full - hold): a variance between its held and its fully forgotten value.
  static double blend(double hold, double full, double excitation) noexcept {
    return hold + excitation * (full - hold);
  }

 private:
  double speed_reference_mps_;
  double yaw_rate_reference_rad_per_s_;
  double tractor_wheelbase_m_;
  double trailer_length_m_;
};

}  // namespace furrow::estimators
