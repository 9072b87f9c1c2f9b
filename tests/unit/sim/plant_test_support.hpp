#pragma once
// Test-only helpers for the plant tests of both hitch layouts: a fixed-step run, the radius of
// the circle a point traces, and the towed bar's relaxation on a straight line.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>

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

/// A straight tractor (delta = 0, eta = 1, mu = 0.8) towing from the hitch angle beta0: every
/// second for `seconds`, beta must follow the towed bar's closed form tan(beta/2) =
/// tan(beta0/2) exp(-s / relaxation_m), s the distance driven (RK4 at 10 ms over a relaxation
/// length of metres at 0.8 m/s: error ~1e-10 rad). Returns the final state.
inline PlantState expect_hitch_angle_relaxes(const TractorTrailerPlant& plant, double beta0,
                                             double relaxation_m, int seconds) {
  PlantState z = plant.aligned_state(0.0, 0.0, 0.0, 1.0);
  z(plant::psid) = -beta0;
  const Traction traction{0.8, 1.0, 1.0};
  double distance_m = 0.0;
  for (int second = 1; second <= seconds; ++second) {
    const double x_before = z(plant::xt);
    run(plant, z, {0.0, 0.0, 62.5}, traction, 1.0);
    distance_m += z(plant::xt) - x_before;
    const double expected =
        2.0 * std::atan(std::tan(beta0 / 2.0) * std::exp(-distance_m / relaxation_m));
    EXPECT_NEAR(TractorTrailerPlant::beta_rad(z), expected, 1e-9) << "after " << second << " s";
  }
  return z;
}

}  // namespace furrow::sim::testing
