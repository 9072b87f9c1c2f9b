#pragma once
// Additive Gaussian sensor noise on the nine outputs, with the paper's standard deviations
// by default (Sec. III-B). Every call draws all nine variates, so whatever the caller does
// with the result (a GNSS dropout, say) the sequence for later ticks is unchanged.

#include <cstdint>

#include "furrow/model/vehicle_layout.hpp"
#include "furrow/sim/gaussian_source.hpp"

namespace furrow::sim {

struct NoiseSigmas {
  double position_m = 0.03;              ///< Each GNSS coordinate x^t, y^t, x^i, y^i.
  double speed_mps = 0.1;                ///< Wheel encoders.
  double tractor_steering_rad = 0.0175;  ///< Front-wheel potentiometer.
  double trailer_steering_rad = 0.0175;  ///< Trailer joint sensor.
  double hydrostat_pct = 3.0;
  double drawbar_angle_rad = 0.0175;  ///< beta at RJ1.
};

class MeasurementNoise {
 public:
  MeasurementNoise(const NoiseSigmas& sigmas, std::uint64_t seed) noexcept;

  void reseed(std::uint64_t seed) noexcept { source_.reseed(seed); }
  /// Adds sigma_j * N(0, 1) to each output j (a zero sigma adds exactly 0).
  void apply(model::OutputVector& outputs) noexcept;

  const model::OutputVector& sigmas() const noexcept { return sigmas_; }

 private:
  model::OutputVector sigmas_;
  GaussianSource source_;
};

}  // namespace furrow::sim
