// ReferencePath: closest point, look-ahead point and signed errors on analytic references.
#include "reference_path.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "test_references.hpp"

namespace pure_pursuit {
namespace {

using testing::CircleReference;
using testing::StraightReference;

const furrow::model::VehicleConstants kVehicle{};

TEST(ReferencePath, FindsTheFootPointOnAStraightBetweenSamples) {
  const StraightReference line(1.0, 100.0, kVehicle);
  const ReferencePath path(kTractor, 5.0, 0.05);
  // 0.5 m left of the line at x = 10.013 m, searched around t = 9 s: the foot point is
  // x = 10.013 exactly (projection onto a chord of a straight is exact), between samples.
  const PathPoint foot = path.closest(line, {10.013, 0.5}, 9.0);
  EXPECT_NEAR(foot.time_s, 10.013, 1e-9);
  EXPECT_NEAR(cross_track_m(foot, {10.013, 0.5}), 0.5, 1e-9);
  EXPECT_NEAR(cross_track_m(foot, {10.013, -0.5}), -0.5, 1e-9);
}

TEST(ReferencePath, MeasuresLagPositiveWhenBehindTheReferencePoint) {
  const StraightReference line(1.0, 100.0, kVehicle);
  const ReferencePath path(kTractor, 5.0, 0.05);
  EXPECT_NEAR(along_track_lag_m(path.at(line, 10.0), {9.2, 0.3}), 0.8, 1e-12);
  EXPECT_NEAR(along_track_lag_m(path.at(line, 10.0), {10.5, 0.0}), -0.5, 1e-12);
}

TEST(ReferencePath, FindsTheCircleFootPointWithinTheChordSagitta) {
  const double radius_m = 6.0;
  const CircleReference circle(radius_m, 1.0, 100.0, kVehicle);
  const ReferencePath path(kTractor, 5.0, 0.05);
  // A point 0.3 m outside the circle at angle 1 rad: the foot point is on the same ray.
  // Chords of 0.05 m deviate from the arc by at most c^2 / (8 R) = 5.2e-5 m.
  const double angle_rad = 1.0;
  const Eigen::Vector2d outside((radius_m + 0.3) * std::sin(angle_rad),
                                radius_m - (radius_m + 0.3) * std::cos(angle_rad));
  const PathPoint foot = path.closest(circle, outside, 5.5);
  EXPECT_NEAR(foot.time_s, radius_m * angle_rad, 1e-3);
  // Outside a left turn is to the right of the path.
  EXPECT_NEAR(cross_track_m(foot, outside), -0.3, 1e-4);
}

TEST(ReferencePath, StaysOnTheNearbyPartOfThePathWhenAFarPartIsCloser) {
  // Around t = 0 the window [-5, 5] s holds only the start of the circle; the point near the
  // opposite side (t = pi R) must not be found.
  const double radius_m = 6.0;
  const CircleReference circle(radius_m, 1.0, 100.0, kVehicle);
  const ReferencePath path(kTractor, 5.0, 0.05);
  const PathPoint foot = path.closest(circle, {0.0, 2.0 * radius_m}, 0.0);
  EXPECT_LE(foot.time_s, 5.0 + 0.05);  // The window plus one refining step.
}

TEST(ReferencePath, PlacesTheLookAheadPointAtTheRequestedDistance) {
  const StraightReference line(1.0, 100.0, kVehicle);
  const ReferencePath path(kTractor, 5.0, 0.05);
  // From (10, 0.6) a 1.0 m look-ahead meets the line at x = 10 + sqrt(1 - 0.36) = 10.8.
  // Linear interpolation between 0.05 m samples of a convex distance function errs < 1e-3 m.
  const Eigen::Vector2d goal = path.lookahead(line, {10.0, 0.6}, 10.0, 1.0);
  EXPECT_NEAR(goal.x(), 10.8, 1e-3);
  EXPECT_NEAR(goal.y(), 0.0, 1e-12);
}

TEST(ReferencePath, ReturnsTheLastPointWhenThePathEndsBeforeTheLookAhead) {
  const StraightReference line(1.0, 20.0, kVehicle);
  const ReferencePath path(kTractor, 5.0, 0.05);
  const Eigen::Vector2d goal = path.lookahead(line, {19.5, 0.0}, 19.5, 2.0);
  EXPECT_DOUBLE_EQ(goal.x(), 20.0);
}

TEST(ReferencePath, FollowsTheTrailerEntriesOfTheState) {
  const StraightReference line(1.0, 100.0, kVehicle);
  const ReferencePath trailer_path(kTrailer, 5.0, 0.05);
  // The trailer reference runs L^d + L^i = 2.4 m behind the tractor's.
  EXPECT_NEAR(trailer_path.at(line, 10.0).position.x(), 7.6, 1e-12);
}

}  // namespace
}  // namespace pure_pursuit
