#include "furrow/nmhe/learnt_traction.hpp"

#include <algorithm>
#include <cmath>

namespace furrow::nmhe {

LearntTraction::LearntTraction(double period_s, double memory_s) noexcept
    : decay_(std::exp(-period_s / memory_s)) {}

void LearntTraction::reset() noexcept {
  information_ = 0.0;
  value_ = 0.0;
}

void LearntTraction::observe(double value, double excitation) noexcept {
  if (!(excitation > 0.0) || !std::isfinite(value)) return;
  const double weight = std::min(excitation, 1.0);
  information_ = decay_ * information_ + weight;
  value_ += weight / information_ * (value - value_);
}

}  // namespace furrow::nmhe
