#include "furrow/nmhe/arrival_forgetting.hpp"

#include "furrow/model/vehicle_layout.hpp"

namespace furrow::nmhe {

namespace {
namespace st = model::state;
}  // namespace

ArrivalForgetting::ArrivalForgetting(const NmheOptions& options,
                                     const model::VehicleConstants& constants, Eigen::VectorXd full,
                                     Eigen::VectorXd hold, int mu_index, int kappa_index,
                                     int eta_index)
    : rule_(options.excitation_speed_mps, options.excitation_yaw_rate_rad_per_s, constants),
      full_(std::move(full)),
      hold_(std::move(hold)),
      mu_(mu_index),
      kappa_(kappa_index),
      eta_(eta_index) {}

Excitation ArrivalForgetting::excitation(const Eigen::Ref<const Eigen::VectorXd>& z0,
                                         double delta_t, double delta_i,
                                         bool gnss_in_window) const noexcept {
  return rule_.of(z0(mu_) * z0(st::v), delta_t, delta_i, gnss_in_window);
}

void ArrivalForgetting::variance(const Excitation& e,
                                 Eigen::Ref<Eigen::VectorXd> variance) const noexcept {
  variance = full_;  // Speed and beta: measured at every node, always forgotten.
  const auto blend = [&](int i, double excitation) {
    variance(i) = estimators::TractionExcitation::blend(hold_(i), full_(i), excitation);
  };
  for (int i : {st::xt, st::yt, st::xi, st::yi}) blend(i, e.position);
  for (int i : {st::psit, st::psii}) blend(i, e.heading);
  blend(mu_, e.mu);
  blend(kappa_, e.kappa);
  blend(eta_, e.eta);
}

}  // namespace furrow::nmhe
