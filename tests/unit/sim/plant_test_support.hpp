#pragma once
// Test-only helpers for the plant tests of both hitch layouts: a fixed-step run and the radius
// of the circle a point traces.

#include <cmath>

#include <Eigen/Core>

#include "furrow/sim/tractor_trailer_plant.hpp"

namespace furrow::sim::testing {

inline constexpr double kPlantStepS = 0.01;

/// Runs the plant for duration_s under fixed targets and traction, in steps of kPlantStepS.
inline void run(const TractorTrailerPlant& plant, PlantState& z, const ActuatorTargets& targets,
                const Traction& traction, double duration_s) {
  const int steps = static_cast<int>(std::lround(duration_s / kPlantStepS));
  for (int k = 0; k < steps; ++k) plant.step(z, targets, traction, kPlantStepS);
}

/// Radius of the circle through three points.
inline double circumradius(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                           const Eigen::Vector2d& c) {
  const double ab = (a - b).norm(), bc = (b - c).norm(), ca = (c - a).norm();
  const Eigen::Vector2d u = b - a, w = c - a;
  return ab * bc * ca / (2.0 * std::abs(u.x() * w.y() - u.y() * w.x()));
}

}  // namespace furrow::sim::testing
