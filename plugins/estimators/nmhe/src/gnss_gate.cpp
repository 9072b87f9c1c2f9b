#include "furrow/nmhe/gnss_gate.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>

#include "furrow/model/vehicle_layout.hpp"

namespace furrow::nmhe {

namespace {
namespace st = model::state;
constexpr int kGnssStates[4] = {st::xt, st::yt, st::xi, st::yi};
}  // namespace

GnssGate::GnssGate(double probability, double sigma_position_m, double model_error_m)
    : gate_(4, probability),
      noise_variance_(sigma_position_m * sigma_position_m + model_error_m * model_error_m) {}

double GnssGate::nis(const Eigen::Ref<const Eigen::Vector4d>& fix,
                     const Eigen::Ref<const Eigen::VectorXd>& predicted,
                     const Eigen::Ref<const Eigen::MatrixXd>& covariance) const noexcept {
  Eigen::Vector4d innovation;
  Eigen::Matrix4d innovation_covariance;
  for (int r = 0; r < 4; ++r) {
    innovation(r) = fix(r) - predicted(kGnssStates[r]);
    for (int c = 0; c < 4; ++c) {
      innovation_covariance(r, c) = covariance(kGnssStates[r], kGnssStates[c]);
    }
    innovation_covariance(r, r) += noise_variance_;
  }
  const Eigen::LLT<Eigen::Matrix4d> llt(innovation_covariance);
  if (llt.info() != Eigen::Success || !innovation.allFinite()) {
    return std::numeric_limits<double>::infinity();
  }
  const double value = innovation.dot(llt.solve(innovation));
  return std::isfinite(value) ? value : std::numeric_limits<double>::infinity();
}

}  // namespace furrow::nmhe
