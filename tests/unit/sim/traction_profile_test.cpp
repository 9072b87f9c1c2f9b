// TractionProfile: constant, time steps and spatial patches of wet ground.
#include "furrow/sim/traction_profile.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace furrow::sim {
namespace {

constexpr Traction kDry{1.0, 1.0, 1.0};
constexpr Traction kWet{0.6, 0.8, 0.7};

void expect_traction(const Traction& actual, const Traction& expected, double tolerance = 0.0) {
  EXPECT_NEAR(actual.mu, expected.mu, tolerance);
  EXPECT_NEAR(actual.kappa, expected.kappa, tolerance);
  EXPECT_NEAR(actual.eta, expected.eta, tolerance);
}

TEST(TractionProfile, ConstantModeIsTheSameEverywhereAndAlways) {
  const TractionProfile profile({.mode = TractionMode::constant, .base = kWet});
  expect_traction(profile.at(0.0, 0.0, 0.0), kWet);
  expect_traction(profile.at(1e4, -300.0, 52.0), kWet);
}

TEST(TractionProfile, StepsSwitchExactlyAtTheirStartTimes) {
  const Traction muddy{0.4, 0.5, 0.6};
  const TractionProfile profile(
      {.mode = TractionMode::steps, .base = kDry, .steps = {{5.0, kWet}, {10.0, muddy}}});
  expect_traction(profile.at(0.0, 0, 0), kDry);
  expect_traction(profile.at(4.999, 0, 0), kDry);
  expect_traction(profile.at(5.0, 0, 0), kWet);
  expect_traction(profile.at(9.999, 0, 0), kWet);
  expect_traction(profile.at(10.0, 0, 0), muddy);
  expect_traction(profile.at(1e6, 0, 0), muddy);
}

TEST(TractionProfile, RectanglePatchAppliesInsideAndBlendsOverItsTransitionBand) {
  TractionPatch patch;
  patch.x_min_m = 10.0;
  patch.x_max_m = 20.0;
  patch.y_min_m = -5.0;
  patch.y_max_m = 5.0;
  patch.values = kWet;
  const TractionProfile profile(
      {.mode = TractionMode::patches, .base = kDry, .patches = {patch}, .patch_transition_m = 2.0});
  expect_traction(profile.at(0.0, 10.0, 0.0), kWet);
  expect_traction(profile.at(0.0, 15.0, 4.9), kWet);
  expect_traction(profile.at(0.0, 7.9, 0.0), kDry);
  expect_traction(profile.at(0.0, 15.0, 7.01), kDry);
  // Halfway through the band the smoothstep 3s^2 - 2s^3 is exactly 1/2.
  expect_traction(profile.at(0.0, 9.0, 0.0), {0.8, 0.9, 0.85}, 1e-15);
  // A quarter of the way in from the outer edge (s = 1/4): weight 5/32.
  const double w = 5.0 / 32.0;
  expect_traction(profile.at(0.0, 21.5, 0.0), {1 - 0.4 * w, 1 - 0.2 * w, 1 - 0.3 * w}, 1e-15);
  // Outside a corner the distance is Euclidean: (21.2, 6.6) is 2 m from (20, 5).
  expect_traction(profile.at(0.0, 21.2, 6.6), kDry, 1e-12);
}

TEST(TractionProfile, CirclePatchUsesTheDistanceFromItsRim) {
  TractionPatch patch;
  patch.shape = TractionPatch::Shape::circle;
  patch.center_x_m = 3.0;
  patch.center_y_m = 4.0;
  patch.radius_m = 2.0;
  patch.values = kWet;
  const TractionProfile profile(
      {.mode = TractionMode::patches, .base = kDry, .patches = {patch}, .patch_transition_m = 1.0});
  expect_traction(profile.at(0.0, 3.0, 4.0), kWet);
  expect_traction(profile.at(0.0, 3.0, 5.99), kWet);
  expect_traction(profile.at(0.0, 3.0, 6.5), {0.8, 0.9, 0.85}, 1e-12);
  expect_traction(profile.at(0.0, 0.0, 0.0), kDry);  // 5 m from the centre.
}

TEST(TractionProfile, ZeroTransitionGivesAHardEdge) {
  TractionPatch patch;
  patch.x_min_m = 0.0;
  patch.x_max_m = 1.0;
  patch.y_min_m = 0.0;
  patch.y_max_m = 1.0;
  patch.values = kWet;
  const TractionProfile profile(
      {.mode = TractionMode::patches, .base = kDry, .patches = {patch}, .patch_transition_m = 0.0});
  expect_traction(profile.at(0.0, 1.0, 1.0), kWet);
  expect_traction(profile.at(0.0, 1.0 + 1e-12, 0.5), kDry);
}

TEST(TractionProfile, LaterPatchesLieOnTopOfEarlierOnes) {
  TractionPatch wet;
  wet.x_min_m = 0.0;
  wet.x_max_m = 10.0;
  wet.y_min_m = 0.0;
  wet.y_max_m = 10.0;
  wet.values = kWet;
  TractionPatch puddle = wet;
  puddle.x_min_m = 4.0;
  puddle.x_max_m = 6.0;
  puddle.values = {0.3, 0.3, 0.3};
  const TractionProfile profile({.mode = TractionMode::patches,
                                 .base = kDry,
                                 .patches = {wet, puddle},
                                 .patch_transition_m = 0.0});
  expect_traction(profile.at(0.0, 5.0, 5.0), {0.3, 0.3, 0.3});
  expect_traction(profile.at(0.0, 2.0, 5.0), kWet);
}

TEST(TractionProfile, ClampsEveryCoefficientToTheUnitInterval) {
  const TractionProfile profile({.mode = TractionMode::constant, .base = {1.2, -0.1, 0.5}});
  expect_traction(profile.at(0.0, 0.0, 0.0), {1.0, 0.0, 0.5});
}

}  // namespace
}  // namespace furrow::sim
