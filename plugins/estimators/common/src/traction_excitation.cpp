#include "furrow/estimators/traction_excitation.hpp"

#include <algorithm>
#include <cmath>

namespace furrow::estimators {

namespace {
/// min(1, (value / reference)^2).
double saturated_square(double value, double reference) noexcept {
  const double ratio = value / reference;
  return std::min(1.0, ratio * ratio);
}
}  // namespace

TractionExcitation::TractionExcitation(double speed_reference_mps,
                                       double yaw_rate_reference_rad_per_s,
                                       const model::VehicleConstants& vehicle) noexcept
    : speed_reference_mps_(speed_reference_mps),
      yaw_rate_reference_rad_per_s_(yaw_rate_reference_rad_per_s),
      tractor_wheelbase_m_(vehicle.tractor_wheelbase_m),
      trailer_length_m_(vehicle.trailer_length_m) {}

Excitation TractionExcitation::of(double ground_mps, double delta_t_rad, double delta_i_rad,
                                  bool gnss) const noexcept {
  Excitation e;
  const double g = gnss ? 1.0 : 0.0;
  const double speed_mps = std::max(0.0, ground_mps);
  e.position = g;
  e.heading = g * saturated_square(speed_mps, speed_reference_mps_);
  e.mu = e.heading;
  e.kappa = g * saturated_square(speed_mps * std::abs(delta_t_rad) / tractor_wheelbase_m_,
                                 yaw_rate_reference_rad_per_s_);
  e.eta = g * saturated_square(speed_mps * std::abs(delta_i_rad) / trailer_length_m_,
                               yaw_rate_reference_rad_per_s_);
  return e;
}

}  // namespace furrow::estimators
