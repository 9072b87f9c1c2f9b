// The field-rows reference: parallel rows joined by semicircle or bulb headland turns; a
// continuous path within the minimum turn radius, straight rows and curved turns, and a trailer
// towed on the hitch layout exactly as the figure-8's.
#include "furrow/reference/field_rows_reference.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "furrow/model/hitch_geometry.hpp"
#include "furrow/reference/figure8_reference.hpp"

namespace furrow::reference {
namespace {

constexpr double kPi = std::numbers::pi;

PathReference build(const FieldRowsOptions& options, const model::VehicleConstants& vehicle = {}) {
  auto built = make_field_rows(options, vehicle);
  EXPECT_TRUE(built) << built.error();
  return std::move(built).value();
}

FieldRowsOptions bulb_options() {
  FieldRowsOptions options;
  options.row_spacing_m = 3.0;  // Below 2 x 4 m: bulb turns.
  options.turn_radius_m = 4.0;
  return options;
}

TEST(FieldRowsReference, TheSpacingChoosesSemicirclesOrBulbTurns) {
  FieldRowsOptions options;
  options.row_spacing_m = 8.0;
  options.turn_radius_m = 4.0;
  EXPECT_EQ(headland_turn(options), HeadlandTurn::semicircle);
  const auto semicircles = field_rows_pieces(options);
  ASSERT_EQ(semicircles.size(), 7u);  // 4 rows, 3 turns of one arc each.
  EXPECT_NEAR(semicircles[1].length_m, kPi * 4.0, 1e-12);
  EXPECT_NEAR(semicircles[1].curvature_per_m, 0.25, 1e-12);
  EXPECT_NEAR(semicircles[3].curvature_per_m, -0.25, 1e-12);  // The next turn goes right.
  EXPECT_EQ(headland_turn(bulb_options()), HeadlandTurn::bulb);
  EXPECT_EQ(field_rows_pieces(bulb_options()).size(), 4u + 3u * 3u);  // Three arcs per turn.
}

TEST(FieldRowsReference, RowsAreParallelSpacedAndDrivenInAlternateDirections) {
  for (const FieldRowsOptions& base : {FieldRowsOptions{}, bulb_options()}) {
    FieldRowsOptions options = base;
    options.start_x_m = 5.0;
    options.start_y_m = -2.0;
    options.start_heading_rad = 0.3;
    options.first_turn_left = false;  // Rows stack to the right of the first one.
    const PathReference reference = build(options);
    const auto pieces = field_rows_pieces(options);
    double s_m = 0.0;
    int row = 0;
    for (const PathPiece& piece : pieces) {
      if (piece.segment == Segment::straight) {
        const ReferencePoint start = reference.at(s_m / options.speed_mps + 1e-9);
        // Odd rows start at the far end; "left" of the heading is (-sin, cos).
        const double along_m = row % 2 ? options.row_length_m : 0.0;
        const double left_m = -row * options.row_spacing_m;  // They stack to the right.
        EXPECT_NEAR(start.state(model::state::xt),
                    5.0 + along_m * std::cos(0.3) - left_m * std::sin(0.3), 1e-6);
        EXPECT_NEAR(start.state(model::state::yt),
                    -2.0 + along_m * std::sin(0.3) + left_m * std::cos(0.3), 1e-6);
        EXPECT_NEAR(std::remainder(start.state(model::state::psit) - 0.3 - row * kPi, 2 * kPi), 0.0,
                    1e-9);
        ++row;
      }
      s_m += piece.length_m;
    }
    EXPECT_EQ(row, 4);
    EXPECT_NEAR(reference.duration_s(), s_m / options.speed_mps, 1e-9);
  }
}

TEST(FieldRowsReference, PositionAndHeadingAreContinuousWithinTheMinimumRadius) {
  for (const FieldRowsOptions& options : {FieldRowsOptions{}, bulb_options()}) {
    const PathReference reference = build(options);
    const double dt_s = 0.01;
    ReferencePoint previous = reference.at(0.0);
    double largest_curvature = 0.0;
    for (double t = dt_s; t <= reference.duration_s(); t += dt_s) {
      const ReferencePoint point = reference.at(t);
      const double step_m =
          std::hypot(point.state(0) - previous.state(0), point.state(1) - previous.state(1));
      EXPECT_LE(step_m, options.speed_mps * dt_s + 1e-9) << t;
      EXPECT_LE(std::abs(point.state(model::state::psit) - previous.state(model::state::psit)),
                options.speed_mps * dt_s / options.turn_radius_m + 1e-9)
          << t;
      EXPECT_LE(std::abs(point.state(model::state::psii) - previous.state(model::state::psii)),
                0.02)
          << t;
      largest_curvature = std::max(largest_curvature, std::abs(reference.curvature_at(t)));
      previous = point;
    }
    EXPECT_LE(largest_curvature, 1.0 / options.turn_radius_m + 1e-12);
    EXPECT_GT(largest_curvature,
              0.99 / (0.5 * std::max(options.row_spacing_m, 2.0 * options.turn_radius_m)));
  }
}

TEST(FieldRowsReference, RowsAreStraightSegmentsAndTurnsCurveSegments) {
  const FieldRowsOptions options;
  const PathReference reference = build(options);
  const double row_s = options.row_length_m / options.speed_mps;
  const double turn_s = kPi * 0.5 * options.row_spacing_m / options.speed_mps;
  EXPECT_EQ(reference.at(0.5 * row_s).segment, Segment::straight);
  EXPECT_EQ(reference.at(row_s + 0.5 * turn_s).segment, Segment::curve);
  EXPECT_EQ(reference.at(1.5 * row_s + turn_s).segment, Segment::straight);
  int changes = 0;
  Segment last = reference.at(0.0).segment;
  for (double t = 0.0; t <= reference.duration_s(); t += 0.05) {
    if (reference.at(t).segment != last) ++changes;
    last = reference.at(t).segment;
  }
  EXPECT_EQ(changes, 6);  // Into and out of each of the three turns.
  EXPECT_EQ(reference.at(reference.duration_s() + 1.0).state(model::state::v), 0.0);
}

TEST(FieldRowsReference, TheTrailerIsTowedOnTheHitchLayoutAsTheFigure8s) {
  // A path of the figure-8's own pieces must give the figure-8's trailer, on either layout.
  for (const model::HitchLayout layout :
       {model::HitchLayout::forward, model::HitchLayout::drawbar}) {
    model::VehicleConstants vehicle;
    vehicle.hitch_layout = layout;
    Figure8Options figure;
    figure.start_heading_rad = 0.4;
    const Figure8Reference eight(figure, vehicle);
    const Figure8Geometry& g = eight.geometry();
    PathOptions path;
    const double k = 1.0 / figure.curve_radius_m;
    path.pieces = {{Segment::straight, figure.straight_length_m, 0.0},
                   {Segment::curve, g.arc_length_m, k},
                   {Segment::straight, figure.straight_length_m, 0.0},
                   {Segment::curve, g.arc_length_m, -k}};
    path.start_heading_rad = 0.4;
    auto built = PathReference::create(path, vehicle);
    ASSERT_TRUE(built) << built.error();
    for (double t = 0.0; t <= eight.duration_s(); t += 0.37) {
      const auto expected = eight.at(t).state;
      const auto actual = built.value().at(t).state;
      EXPECT_LT((expected - actual).cwiseAbs().maxCoeff(), 1e-9) << "t = " << t;
    }
  }
}

TEST(FieldRowsReference, TheTrailerWheelStaysItsBarLengthBehindTheHinge) {
  model::VehicleConstants vehicle;
  vehicle.hitch_layout = model::HitchLayout::drawbar;
  const PathReference reference = build(bulb_options(), vehicle);
  const model::TowedBar bar = model::towed_bar(vehicle);
  for (double t = 0.0; t <= reference.duration_s(); t += 0.5) {
    const auto s = reference.at(t).state;
    const double hinge_x = s(model::state::xt) + bar.hinge_ahead_m * std::cos(s(2));
    const double hinge_y = s(model::state::yt) + bar.hinge_ahead_m * std::sin(s(2));
    EXPECT_NEAR(std::hypot(s(model::state::xi) - hinge_x, s(model::state::yi) - hinge_y),
                bar.bar_length_m, 1e-9);
  }
}

TEST(FieldRowsReference, BadOptionsAreRefusedWithTheOptionNamed) {
  FieldRowsOptions options;
  options.rows = 0;
  EXPECT_EQ(make_field_rows(options, {}).error(), "FieldRowsOptions.rows must be >= 1, got 0");
  options = FieldRowsOptions{};
  options.row_spacing_m = -1.0;
  EXPECT_EQ(make_field_rows(options, {}).error(),
            "FieldRowsOptions.row_spacing_m must be a finite number >= 0, got -1");
  options = FieldRowsOptions{};
  options.turn_radius_m = 1.0;  // Bulb turns of 1 m: tighter than the 1.3 m trailer follows.
  options.row_spacing_m = 1.5;
  EXPECT_EQ(make_field_rows(options, {}).error(),
            "PathOptions.pieces[1]: radius 1 m is not above the trailer distance 1.3 m (a towed "
            "trailer cannot follow a tighter circle)");
}

}  // namespace
}  // namespace furrow::reference
