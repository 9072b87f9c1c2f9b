#include "furrow/nmhe/arrival_forgetting.hpp"

#include <algorithm>
#include <cmath>

#include "furrow/model/vehicle_layout.hpp"

namespace furrow::nmhe {

namespace {
namespace st = model::state;

/// min(1, (value / reference)^2): quadratic because the information a sample carries about a
/// parameter grows with the square of the output's sensitivity to it.
double saturated_square(double value, double reference) noexcept {
  const double ratio = value / reference;
  return std::min(1.0, ratio * ratio);
}
}  // namespace

ArrivalForgetting::ArrivalForgetting(const NmheOptions& options,
                                     const model::VehicleConstants& constants, Eigen::VectorXd full,
                                     Eigen::VectorXd hold, int mu_index, int kappa_index,
                                     int eta_index)
    : speed_reference_mps_(options.excitation_speed_mps),
      yaw_rate_reference_(options.excitation_yaw_rate_rad_per_s),
      tractor_wheelbase_m_(constants.tractor_wheelbase_m),
      trailer_length_m_(constants.trailer_length_m),
      full_(std::move(full)),
      hold_(std::move(hold)),
      mu_(mu_index),
      kappa_(kappa_index),
      eta_(eta_index) {}

Excitation ArrivalForgetting::excitation(const Eigen::Ref<const Eigen::VectorXd>& z0,
                                         double delta_t, double delta_i,
                                         bool gnss_in_window) const noexcept {
  Excitation e;
  const double g = gnss_in_window ? 1.0 : 0.0;
  const double ground_mps = std::max(0.0, z0(mu_) * z0(st::v));
  e.position = g;
  e.heading = g * saturated_square(ground_mps, speed_reference_mps_);
  e.mu = e.heading;
  e.kappa = g * saturated_square(ground_mps * std::abs(delta_t) / tractor_wheelbase_m_,
                                 yaw_rate_reference_);
  e.eta =
      g * saturated_square(ground_mps * std::abs(delta_i) / trailer_length_m_, yaw_rate_reference_);
  return e;
}

void ArrivalForgetting::variance(const Excitation& e,
                                 Eigen::Ref<Eigen::VectorXd> variance) const noexcept {
  variance = full_;  // Speed and beta: measured at every node, always forgotten.
  const auto blend = [&](int i, double excitation) {
    variance(i) = hold_(i) + excitation * (full_(i) - hold_(i));
  };
  for (int i : {st::xt, st::yt, st::xi, st::yi}) blend(i, e.position);
  for (int i : {st::psit, st::psii}) blend(i, e.heading);
  blend(mu_, e.mu);
  blend(kappa_, e.kappa);
  blend(eta_, e.eta);
}

}  // namespace furrow::nmhe
