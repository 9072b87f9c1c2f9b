#include "furrow/sim/traction_profile.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace furrow::sim {

namespace {
Traction clamped(const Traction& t) noexcept {
  return {std::clamp(t.mu, 0.0, 1.0), std::clamp(t.kappa, 0.0, 1.0), std::clamp(t.eta, 0.0, 1.0)};
}

Traction blend(const Traction& from, const Traction& to, double weight) noexcept {
  if (weight >= 1.0) return to;  // Exactly the patch's values inside it.
  return {from.mu + weight * (to.mu - from.mu), from.kappa + weight * (to.kappa - from.kappa),
          from.eta + weight * (to.eta - from.eta)};
}
}  // namespace

double TractionPatch::distance_m(double x_m, double y_m) const noexcept {
  if (shape == Shape::circle) {
    return std::max(0.0, std::hypot(x_m - center_x_m, y_m - center_y_m) - radius_m);
  }
  const double dx = std::max({x_min_m - x_m, 0.0, x_m - x_max_m});
  const double dy = std::max({y_min_m - y_m, 0.0, y_m - y_max_m});
  return std::hypot(dx, dy);
}

TractionProfile::TractionProfile(TractionProfileSettings settings)
    : settings_(std::move(settings)) {}

Traction TractionProfile::at(double time_s, double x_m, double y_m) const noexcept {
  switch (settings_.mode) {
    case TractionMode::constant:
      return clamped(settings_.base);
    case TractionMode::steps:
      return clamped(from_steps(time_s));
    case TractionMode::patches:
      return clamped(from_patches(x_m, y_m));
  }
  return clamped(settings_.base);
}

Traction TractionProfile::from_steps(double time_s) const noexcept {
  Traction current = settings_.base;
  for (const TractionStep& step : settings_.steps) {
    if (time_s < step.start_s) break;
    current = step.values;
  }
  return current;
}

Traction TractionProfile::from_patches(double x_m, double y_m) const noexcept {
  // Later patches lie on top of earlier ones where they overlap.
  Traction current = settings_.base;
  for (const TractionPatch& patch : settings_.patches) {
    const double weight = patch_weight(patch, x_m, y_m);
    if (weight > 0.0) current = blend(current, patch.values, weight);
  }
  return current;
}

double TractionProfile::patch_weight(const TractionPatch& patch, double x_m,
                                     double y_m) const noexcept {
  const double distance = patch.distance_m(x_m, y_m);
  if (distance <= 0.0) return 1.0;
  const double band = settings_.patch_transition_m;
  if (distance >= band) return 0.0;
  const double s = 1.0 - distance / band;
  return s * s * (3.0 - 2.0 * s);
}

}  // namespace furrow::sim
