#include "furrow/sim/gaussian_source.hpp"

#include <cmath>
#include <numbers>

namespace furrow::sim {

void GaussianSource::reseed(std::uint64_t seed) noexcept {
  engine_.seed(seed);
  has_spare_ = false;
  spare_ = 0.0;
}

double GaussianSource::uniform_open_zero() noexcept {
  constexpr double kScale = 1.0 / 9007199254740992.0;  // 2^-53
  return (static_cast<double>(engine_() >> 11) + 1.0) * kScale;
}

double GaussianSource::next() noexcept {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  const double radius = std::sqrt(-2.0 * std::log(uniform_open_zero()));
  const double angle = 2.0 * std::numbers::pi * uniform_open_zero();
  spare_ = radius * std::sin(angle);
  has_spare_ = true;
  return radius * std::cos(angle);
}

}  // namespace furrow::sim
