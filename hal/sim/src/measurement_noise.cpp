#include "furrow/sim/measurement_noise.hpp"

namespace furrow::sim {

MeasurementNoise::MeasurementNoise(const NoiseSigmas& sigmas, std::uint64_t seed) noexcept
    : source_(seed) {
  namespace out = model::output;
  sigmas_(out::xt) = sigmas.position_m;
  sigmas_(out::yt) = sigmas.position_m;
  sigmas_(out::xi) = sigmas.position_m;
  sigmas_(out::yi) = sigmas.position_m;
  sigmas_(out::v) = sigmas.speed_mps;
  sigmas_(out::delta_t) = sigmas.tractor_steering_rad;
  sigmas_(out::delta_i) = sigmas.trailer_steering_rad;
  sigmas_(out::hp) = sigmas.hydrostat_pct;
  sigmas_(out::beta) = sigmas.drawbar_angle_rad;
}

void MeasurementNoise::apply(model::OutputVector& outputs) noexcept {
  for (int j = 0; j < model::kOutputSize; ++j) outputs(j) += sigmas_(j) * source_.next();
}

}  // namespace furrow::sim
