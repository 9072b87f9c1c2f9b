// Contract of Figure8Reference: the paper's 8-shaped, time-based reference. The tractor drives two
// crossing straights joined by two tangent arcs at constant speed; the trailer follows as a towed
// rigid body L^d + L^i behind the tractor's reference point.

#include "furrow/reference/figure8_reference.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "allocation_counter.hpp"

namespace furrow::reference {
namespace {

using model::state::psii;
using model::state::psit;
using model::state::v;
using model::state::xi;
using model::state::xt;
using model::state::yi;
using model::state::yt;

constexpr double kPi = std::numbers::pi;

double angle_difference(double a, double b) {
  return std::remainder(a - b, 2.0 * kPi);
}

struct Xy {
  double x, y;
};
Xy tractor_xy(const ReferencePoint& p) {
  return {p.state(xt), p.state(yt)};
}
Xy trailer_xy(const ReferencePoint& p) {
  return {p.state(xi), p.state(yi)};
}
double distance(Xy a, Xy b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}

/// Times of the segment changes of one lap, from the geometry: L/v, (L + arc)/v, (2L + arc)/v.
std::vector<double> boundaries_s(const Figure8Reference& ref) {
  const Figure8Options& o = ref.options();
  const Figure8Geometry& g = ref.geometry();
  std::vector<double> times;
  for (int lap = 0; lap < o.laps; ++lap) {
    const double lap_start_m = lap * g.lap_length_m;
    for (const double s_m : {0.0, o.straight_length_m, o.straight_length_m + g.arc_length_m,
                             2 * o.straight_length_m + g.arc_length_m}) {
      times.push_back((lap_start_m + s_m) / o.speed_mps);
    }
  }
  times.push_back(ref.duration_s());
  return times;
}

bool near_boundary(const Figure8Reference& ref, double t, double margin_s) {
  for (const double b : boundaries_s(ref)) {
    if (std::abs(t - b) <= margin_s) return true;
  }
  return false;
}

/// The option sets every geometric property is checked on.
std::vector<Figure8Options> option_sets() {
  Figure8Options paper_like;  // defaults: L 20 m, R 6 m, 1 m/s, one lap, left first
  Figure8Options fast_right;
  fast_right.straight_length_m = 12.0;
  fast_right.curve_radius_m = 4.0;
  fast_right.speed_mps = 2.5;
  fast_right.laps = 2;
  fast_right.first_turn = Turn::right;
  fast_right.start_x_m = 17.0;
  fast_right.start_y_m = -4.0;
  fast_right.start_heading_rad = 2.0;
  return {paper_like, fast_right};
}

TEST(Figure8Reference, GeometryFollowsFromStraightLengthAndCurveRadius) {
  const Figure8Reference ref(Figure8Options{}, model::VehicleConstants{});
  const Figure8Geometry& g = ref.geometry();
  // L = 20, R = 6: d = sqrt(10^2 + 6^2) = 11.66190378969060, theta = atan(6 / 10) =
  // 0.5404195002705842, sweep = pi + 2 theta = 4.222431654130961, arc = 6 * sweep =
  // 25.33458992478577, lap = 2 * 20 + 2 * arc = 90.66917984957153 m, 90.669... s at 1 m/s.
  EXPECT_NEAR(g.centre_offset_m, 11.66190378969060, 1e-13);
  EXPECT_NEAR(g.crossing_angle_rad, 0.5404195002705842, 1e-15);
  EXPECT_NEAR(g.arc_sweep_rad, 4.222431654130961, 1e-14);
  EXPECT_NEAR(g.arc_length_m, 25.33458992478577, 1e-13);
  EXPECT_NEAR(g.lap_length_m, 90.66917984957153, 1e-12);
  EXPECT_NEAR(ref.duration_s(), 90.66917984957153, 1e-12);
  // Forward hitch (default): hinge L^d = 1.1 ahead of the rear wheel, wheel L^i = 1.3 behind it.
  EXPECT_DOUBLE_EQ(g.trailer_hinge_ahead_m, 1.1);
  EXPECT_DOUBLE_EQ(g.trailer_distance_m, 1.3);
  const Figure8Reference drawbar(
      Figure8Options{}, model::VehicleConstants{.hitch_layout = model::HitchLayout::drawbar});
  EXPECT_DOUBLE_EQ(drawbar.geometry().trailer_hinge_ahead_m, 0.0);
  EXPECT_DOUBLE_EQ(drawbar.geometry().trailer_distance_m, 2.4);  // L^d 1.1 + L^i 1.3

  // The straights cross at their midpoints, at 2 theta, and both arcs lie on circles of radius
  // R whose centres are 2 d apart: checked from the positions themselves.
  const double v_mps = ref.options().speed_mps;
  const ReferencePoint mid1 = ref.at(10.0 / v_mps);
  const ReferencePoint mid2 = ref.at((20.0 + g.arc_length_m + 10.0) / v_mps);
  EXPECT_LT(distance(tractor_xy(mid1), tractor_xy(mid2)), 1e-12);
  EXPECT_NEAR(std::abs(angle_difference(mid1.state(psit), mid2.state(psit))),
              kPi - 2.0 * g.crossing_angle_rad, 1e-12);
  // Circle centre of a left arc: R to the left of the tractor; of a right arc, R to the right.
  auto centre = [&](double t, double side) {
    const ReferencePoint p = ref.at(t);
    return Xy{p.state(xt) - side * 6.0 * std::sin(p.state(psit)),
              p.state(yt) + side * 6.0 * std::cos(p.state(psit))};
  };
  const Xy c1 = centre(20.0 + 1.0, +1.0);
  const Xy c2 = centre(40.0 + g.arc_length_m + 1.0, -1.0);
  for (double s = 0.0; s <= g.arc_length_m; s += 0.5) {
    EXPECT_NEAR(distance(tractor_xy(ref.at(20.0 + s)), c1), 6.0, 1e-12);
    EXPECT_NEAR(distance(tractor_xy(ref.at(40.0 + g.arc_length_m + s)), c2), 6.0, 1e-12);
  }
  EXPECT_NEAR(distance(c1, c2), 2.0 * g.centre_offset_m, 1e-12);
  // The crossing is midway between the centres.
  EXPECT_NEAR(distance(tractor_xy(mid1), Xy{0.5 * (c1.x + c2.x), 0.5 * (c1.y + c2.y)}), 0.0, 1e-12);
}

TEST(Figure8Reference, TractorMovesContinuouslyAtTheCommandedSpeedAlongItsHeading) {
  for (const Figure8Options& options : option_sets()) {
    SCOPED_TRACE(options.speed_mps);
    const Figure8Reference ref(options, model::VehicleConstants{});
    constexpr double kDtS = 1e-3;
    const double speed = options.speed_mps;
    double max_jump_m = 0.0;
    double max_speed_error = 0.0;
    double max_heading_error_rad = 0.0;
    const int samples = static_cast<int>(ref.duration_s() / kDtS);
    ReferencePoint previous = ref.at(0.0);
    for (int k = 1; k <= samples; ++k) {
      const double t = k * kDtS;
      const ReferencePoint now = ref.at(t);
      max_jump_m = std::max(max_jump_m, distance(tractor_xy(now), tractor_xy(previous)));
      if (k + 1 <= samples) {
        // Central difference over 2 dt: on an arc the chord is shorter than the arc by the
        // factor sin(a)/a, a = v dt / R <= 2.5e-3 / 4, i.e. 6.5e-8 relative; rounding
        // ~ 1e-15 * 40 m / 2e-3 s = 2e-11. Tolerance: 1e-6 relative.
        const ReferencePoint next = ref.at(t + kDtS);
        const double dx = next.state(xt) - previous.state(xt);
        const double dy = next.state(yt) - previous.state(yt);
        max_speed_error =
            std::max(max_speed_error, std::abs(std::hypot(dx, dy) / (2 * kDtS) - speed) / speed);
        // The chord of an arc is parallel to the tangent at its midpoint; straddling a
        // straight/arc junction it is not (by ~v dt / 4R), so junctions are skipped.
        if (!near_boundary(ref, t, 2 * kDtS)) {
          max_heading_error_rad =
              std::max(max_heading_error_rad,
                       std::abs(angle_difference(std::atan2(dy, dx), now.state(psit))));
        }
      }
      EXPECT_EQ(now.state(v), speed);
      previous = now;
    }
    // Distance over one step is at most the arc length v dt.
    EXPECT_LE(max_jump_m, speed * kDtS * (1 + 1e-9));
    EXPECT_GT(max_jump_m, speed * kDtS * (1 - 1e-6));
    EXPECT_LT(max_speed_error, 1e-6);
    EXPECT_LT(max_heading_error_rad, 1e-8);
  }
}

TEST(Figure8Reference, CurvatureIsInverseRadiusOnCurvesAndZeroOnStraights) {
  for (const Figure8Options& options : option_sets()) {
    const Figure8Reference ref(options, model::VehicleConstants{});
    const double turn = options.first_turn == Turn::left ? 1.0 : -1.0;
    // Curvature from positions alone: (x' y'' - y' x'') / |p'|^3 with central differences,
    // h = 10 ms: relative truncation ~ (v h / R)^2 / 6 < 6.5e-5 / 6; rounding
    // ~ 1e-15 * 40 m / h^2 = 4e-10 1/m. Tolerance 1e-5 1/m. Junctions (where the curvature
    // jumps) are skipped by 2 h.
    constexpr double kH = 1e-2;
    const double radius = options.curve_radius_m;
    int checked_curve = 0;
    int checked_straight = 0;
    for (double t = kH; t < ref.duration_s() - kH; t += 0.05) {
      if (near_boundary(ref, t, 2 * kH)) continue;
      const ReferencePoint a = ref.at(t - kH);
      const ReferencePoint b = ref.at(t);
      const ReferencePoint c = ref.at(t + kH);
      const double x1 = (c.state(xt) - a.state(xt)) / (2 * kH);
      const double y1 = (c.state(yt) - a.state(yt)) / (2 * kH);
      const double x2 = (c.state(xt) - 2 * b.state(xt) + a.state(xt)) / (kH * kH);
      const double y2 = (c.state(yt) - 2 * b.state(yt) + a.state(yt)) / (kH * kH);
      const double curvature = (x1 * y2 - y1 * x2) / std::pow(std::hypot(x1, y1), 3);
      // First arc of a lap turns `turn`, the second the other way.
      const double lap_s = std::fmod(t, ref.geometry().lap_duration_s) * options.speed_mps;
      const bool first_arc = lap_s < options.straight_length_m + ref.geometry().arc_length_m;
      const double expected =
          b.segment == Segment::curve ? (first_arc ? turn : -turn) / radius : 0.0;
      EXPECT_NEAR(curvature, expected, 1e-5) << "t = " << t;
      EXPECT_EQ(ref.curvature_at(t), expected) << "t = " << t;
      ++(b.segment == Segment::curve ? checked_curve : checked_straight);
    }
    EXPECT_GT(checked_curve, 500);
    EXPECT_GT(checked_straight, 300);
  }
}

/// First time in (lo, hi] whose segment differs from that at lo, to 1e-12 s by bisection.
double segment_change_s(const Figure8Reference& ref, double lo, double hi) {
  const Segment first = ref.at(lo).segment;
  while (hi - lo > 1e-12) {
    const double mid = 0.5 * (lo + hi);
    (ref.at(mid).segment == first ? lo : hi) = mid;
  }
  return hi;
}

TEST(Figure8Reference, SegmentsAlternateStraightCurveWithDurationsFromTheGeometry) {
  for (const Figure8Options& options : option_sets()) {
    const Figure8Reference ref(options, model::VehicleConstants{});
    const double straight_s = options.straight_length_m / options.speed_mps;
    const double curve_s = ref.geometry().arc_length_m / options.speed_mps;
    // Scan at 1 ms for the changes, then bisect each to 1e-12 s.
    std::vector<double> changes;
    std::vector<Segment> labels = {ref.at(0.0).segment};
    for (double t = 1e-3; t <= ref.duration_s(); t += 1e-3) {
      if (ref.at(t).segment != labels.back()) {
        changes.push_back(segment_change_s(ref, t - 1e-3, t));
        labels.push_back(ref.at(t).segment);
      }
    }
    ASSERT_EQ(labels.size(), 4u * options.laps);
    ASSERT_EQ(changes.size(), labels.size() - 1);
    for (std::size_t i = 0; i < labels.size(); ++i) {
      EXPECT_EQ(labels[i], i % 2 == 0 ? Segment::straight : Segment::curve);
    }
    // Boundaries are exact by construction: s = v t against the piece lengths; the bisection
    // resolves them to 1e-12 s, and v t carries ~1e-14 relative rounding.
    double previous_s = 0.0;
    for (std::size_t i = 0; i < changes.size(); ++i) {
      const double expected = (i % 2 == 0) ? straight_s : curve_s;
      EXPECT_NEAR(changes[i] - previous_s, expected, 1e-9) << "segment " << i;
      previous_s = changes[i];
    }
    EXPECT_NEAR(ref.duration_s() - previous_s, curve_s, 1e-9);
    EXPECT_EQ(ref.at(ref.duration_s()).segment, Segment::curve);  // the end closes the last arc
  }
}

TEST(Figure8Reference, EachLapEndsWhereItStartedWithTheSameHeading) {
  for (const Figure8Options& options : option_sets()) {
    // Drawbar: its 2.4 m bar relaxes slowly enough to leave lap 2 visibly bent (below).
    const Figure8Reference ref(
        options, model::VehicleConstants{.hitch_layout = model::HitchLayout::drawbar});
    const double lap_s = ref.geometry().lap_duration_s;
    const ReferencePoint start = ref.at(0.0);
    EXPECT_EQ(start.state(xt), options.start_x_m);
    EXPECT_EQ(start.state(yt), options.start_y_m);
    EXPECT_EQ(start.state(psit), options.start_heading_rad);
    for (int lap = 1; lap <= options.laps; ++lap) {
      const ReferencePoint end = ref.at(lap * lap_s);
      // Closure is exact in geometry; the arc formulas round at ~1e-15 * 20 m.
      EXPECT_LT(distance(tractor_xy(end), tractor_xy(start)), 1e-12);
      EXPECT_NEAR(end.state(psit), start.state(psit), 1e-12);  // net heading change is zero
    }
    if (options.laps >= 2) {
      for (double t = 0.0; t < lap_s; t += 0.731) {
        EXPECT_LT(distance(tractor_xy(ref.at(t)), tractor_xy(ref.at(t + lap_s))), 1e-9);
      }
      // The trailer starts lap 2 still bent from the last arc, but the first straight
      // (L / D = 12 / 2.4 = 5 trailer lengths: tan(g / 2) shrinks by e^-5 = 6.7e-3) draws it
      // back: at the end of the straight it is within 0.01 of lap 1's (aligned) state.
      const double end_of_straight_s = options.straight_length_m / options.speed_mps;
      const ReferencePoint lap1 = ref.at(end_of_straight_s);
      const ReferencePoint lap2 = ref.at(end_of_straight_s + lap_s);
      EXPECT_LT(std::abs(lap2.state(psii) - lap1.state(psii)), 1e-2);
      EXPECT_GT(std::abs(ref.at(lap_s).state(psit) - ref.at(lap_s).state(psii)), 0.1);
    }
  }
}

TEST(Figure8Reference, StartPoseRotatesAndTranslatesTheWholeFigureRigidly) {
  Figure8Options at_origin;
  Figure8Options moved = at_origin;
  moved.start_x_m = 5.0;
  moved.start_y_m = -3.0;
  moved.start_heading_rad = 1.0;
  const Figure8Reference a(at_origin, model::VehicleConstants{});
  const Figure8Reference b(moved, model::VehicleConstants{});
  const double c = std::cos(1.0);
  const double s = std::sin(1.0);
  for (double t = 0.0; t <= a.duration_s(); t += 0.37) {
    const ReferencePoint p = a.at(t);
    const ReferencePoint q = b.at(t);
    // Positions ~ 30 m, rotated by different rounding paths: 1e-9 m.
    EXPECT_NEAR(q.state(xt), 5.0 + c * p.state(xt) - s * p.state(yt), 1e-9);
    EXPECT_NEAR(q.state(yt), -3.0 + s * p.state(xt) + c * p.state(yt), 1e-9);
    EXPECT_NEAR(q.state(psit), p.state(psit) + 1.0, 1e-12);
    EXPECT_NEAR(q.state(xi), 5.0 + c * p.state(xi) - s * p.state(yi), 1e-9);
    EXPECT_NEAR(q.state(yi), -3.0 + s * p.state(xi) + c * p.state(yi), 1e-9);
    EXPECT_NEAR(q.state(psii), p.state(psii) + 1.0, 1e-9);
  }
  // A right first turn is the mirror image in the first straight's line (here the x axis).
  Figure8Options mirrored = at_origin;
  mirrored.first_turn = Turn::right;
  const Figure8Reference m(mirrored, model::VehicleConstants{});
  for (double t = 0.0; t <= a.duration_s(); t += 0.37) {
    const ReferencePoint p = a.at(t);
    const ReferencePoint q = m.at(t);
    EXPECT_NEAR(q.state(xt), p.state(xt), 1e-9);
    EXPECT_NEAR(q.state(yt), -p.state(yt), 1e-9);
    EXPECT_NEAR(q.state(psit), -p.state(psit), 1e-12);
    EXPECT_NEAR(q.state(psii), -p.state(psii), 1e-9);
    EXPECT_EQ(q.segment, p.segment);
  }
}

TEST(Figure8Reference, DrawbarTrailerIsTowedAtTheHitchDistanceAndRollsAlongItsOwnHeading) {
  for (const Figure8Options& options : option_sets()) {
    const model::VehicleConstants constants{.hitch_layout = model::HitchLayout::drawbar};
    const Figure8Reference ref(options, constants);
    const double d = constants.hitch_offset_m + constants.trailer_length_m;
    const double v_mps = options.speed_mps;
    constexpr double kH = 1e-3;
    double max_lateral_mps = 0.0;
    double max_tractrix_residual = 0.0;
    for (double t = kH; t < ref.duration_s() - kH; t += 0.013) {
      // At a junction the trailer's acceleration jumps, and a central difference straddling it
      // errs by ~h |jump| / 4 ~ 2e-5: skipped.
      if (near_boundary(ref, t, 2 * kH)) continue;
      const ReferencePoint a = ref.at(t - kH);
      const ReferencePoint b = ref.at(t);
      const ReferencePoint c = ref.at(t + kH);
      // Rigid hitch: exact by construction up to rounding of cos/sin and positions (~30 m).
      EXPECT_NEAR(distance(tractor_xy(b), trailer_xy(b)), d, 1e-12);
      // No side slip: the trailer wheel's velocity is along psi^i. Central differences err by
      // ~h^2 |p'''| / 6 ~ 1e-7 m/s; the Hermite-interpolated heading by < 1e-9 rad.
      const double vx = (c.state(xi) - a.state(xi)) / (2 * kH);
      const double vy = (c.state(yi) - a.state(yi)) / (2 * kH);
      const double heading = b.state(psii);
      max_lateral_mps =
          std::max(max_lateral_mps, std::abs(-std::sin(heading) * vx + std::cos(heading) * vy));
      // The heading obeys the tractrix psi^i' = v sin(psi^t - psi^i) / (L^d + L^i).
      const double rate = (c.state(psii) - a.state(psii)) / (2 * kH);
      max_tractrix_residual =
          std::max(max_tractrix_residual,
                   std::abs(rate - v_mps * std::sin(b.state(psit) - b.state(psii)) / d));
    }
    EXPECT_LT(max_lateral_mps, 1e-6);
    EXPECT_LT(max_tractrix_residual, 1e-6);
  }
}

TEST(Figure8Reference, DrawbarTrailerStartsAlignedAndSettlesOnTheInnerCircleOfEachArc) {
  const model::VehicleConstants constants{.hitch_layout = model::HitchLayout::drawbar};
  const Figure8Reference ref(Figure8Options{}, constants);
  const double d = 2.4;
  // On the first straight the trailer is exactly in line behind the tractor.
  for (double t = 0.0; t <= 20.0; t += 0.5) {
    const ReferencePoint p = ref.at(t);
    EXPECT_EQ(p.state(psii), 0.0);
    EXPECT_NEAR(p.state(xi), t - d, 1e-12);
    EXPECT_EQ(p.state(yi), 0.0);
  }
  // On a circle of radius R the tractrix settles where the yaw gap is asin(D / R) =
  // asin(0.4) = 0.4115168460674880 and the trailer wheel runs on radius sqrt(R^2 - D^2) =
  // 5.499090833947008. Linearised, the gap converges with time constant D / (v cos g) = 2.62 s;
  // each arc lasts 25.3 s, so 0.41 e^(-9.7) = 2.6e-5 remains: tolerance 1e-4.
  const Figure8Geometry& g = ref.geometry();
  const double first_arc_end_s = 20.0 + g.arc_length_m;
  const double second_arc_end_s = ref.duration_s();
  for (const auto& [end_s, side] : {std::pair{first_arc_end_s, 1.0}, {second_arc_end_s, -1.0}}) {
    const ReferencePoint p = ref.at(end_s - 1e-6);
    EXPECT_NEAR(p.state(psit) - p.state(psii), side * 0.4115168460674880, 1e-4);
    const Xy centre{p.state(xt) - side * 6.0 * std::sin(p.state(psit)),
                    p.state(yt) + side * 6.0 * std::cos(p.state(psit))};
    EXPECT_NEAR(distance(trailer_xy(p), centre), 5.499090833947008, 1e-4);
  }
  // Each straight draws it back in line: tan(g / 2) shrinks by e^(-L / D) = e^(-8.3) = 2.4e-4.
  const ReferencePoint end_of_second_straight = ref.at(40.0 + g.arc_length_m - 1e-6);
  EXPECT_LT(std::abs(angle_difference(end_of_second_straight.state(psit),
                                      end_of_second_straight.state(psii))),
            2.0 * std::tan(0.4115168460674880 / 2.0) * std::exp(-20.0 / d) * 1.01);
}

TEST(Figure8Reference, ForwardHitchTrailerKeepsLiFromTheHingeAndRollsAlongItsOwnHeading) {
  for (const Figure8Options& options : option_sets()) {
    const model::VehicleConstants constants;  // forward: hinge 1.1 m ahead, wheel 1.3 m behind it
    const Figure8Reference ref(options, constants);
    const double v_mps = options.speed_mps;
    constexpr double kH = 1e-3;
    double max_lateral_mps = 0.0;
    double max_rate_residual = 0.0;
    for (double t = kH; t < ref.duration_s() - kH; t += 0.013) {
      if (near_boundary(ref, t, 2 * kH)) continue;  // as in the drawbar case
      const ReferencePoint a = ref.at(t - kH);
      const ReferencePoint b = ref.at(t);
      const ReferencePoint c = ref.at(t + kH);
      const Xy hinge{b.state(xt) + 1.1 * std::cos(b.state(psit)),
                     b.state(yt) + 1.1 * std::sin(b.state(psit))};
      EXPECT_NEAR(distance(hinge, trailer_xy(b)), 1.3, 1e-12);
      const double vx = (c.state(xi) - a.state(xi)) / (2 * kH);
      const double vy = (c.state(yi) - a.state(yi)) / (2 * kH);
      const double heading = b.state(psii);
      max_lateral_mps =
          std::max(max_lateral_mps, std::abs(-std::sin(heading) * vx + std::cos(heading) * vy));
      // Eq. (1) with delta^i = 0, beta = psi^t - psi^i and tan(delta^t) / L^t the curvature k:
      // psi^i' = v / L^i (sin g + L^d k cos g).
      const double g = b.state(psit) - b.state(psii);
      const double k = ref.curvature_at(t);
      const double rate = (c.state(psii) - a.state(psii)) / (2 * kH);
      max_rate_residual = std::max(
          max_rate_residual, std::abs(rate - v_mps / 1.3 * (std::sin(g) + 1.1 * k * std::cos(g))));
    }
    EXPECT_LT(max_lateral_mps, 1e-6);
    EXPECT_LT(max_rate_residual, 1e-6);
  }
}

TEST(Figure8Reference, ForwardHitchTrailerRunsJustBehindTheTractorAndSettlesOnEachArc) {
  const Figure8Reference ref(Figure8Options{}, model::VehicleConstants{});
  for (double t = 0.0; t <= 20.0; t += 0.5) {
    const ReferencePoint p = ref.at(t);
    EXPECT_EQ(p.state(psii), 0.0);
    EXPECT_NEAR(p.state(xi), t - 0.2, 1e-12);  // 1.1 ahead, 1.3 back
  }
  // Steady circle of R = 6: right angle at the wheel, R_i = sqrt(36 + 1.21 - 1.69) =
  // 5.959865770300452, yaw gap atan(1.3 / R_i) - atan(1.1 / 6) = 0.03340758...; relaxation
  // length L^i = 1.3 m against a 25.3 m arc: converged far below 1e-6.
  const double trailer_radius = std::sqrt(36.0 + 1.21 - 1.69);
  const double gap = std::atan(1.3 / trailer_radius) - std::atan(1.1 / 6.0);
  const Figure8Geometry& g = ref.geometry();
  for (const auto& [end_s, side] :
       {std::pair{20.0 + g.arc_length_m, 1.0}, {ref.duration_s(), -1.0}}) {
    const ReferencePoint p = ref.at(end_s - 1e-6);
    EXPECT_NEAR(p.state(psit) - p.state(psii), side * gap, 1e-6);
    const Xy centre{p.state(xt) - side * 6.0 * std::sin(p.state(psit)),
                    p.state(yt) + side * 6.0 * std::cos(p.state(psit))};
    EXPECT_NEAR(distance(trailer_xy(p), centre), trailer_radius, 1e-6);
  }
}

TEST(Figure8Reference, HoldsTheStartBeforeTimeZeroAndStopsAtTheEnd) {
  Figure8Options options;
  options.laps = 2;
  const Figure8Reference ref(options, model::VehicleConstants{});
  EXPECT_DOUBLE_EQ(ref.duration_s(), 2 * ref.geometry().lap_duration_s);

  const ReferencePoint start = ref.at(0.0);
  for (const double t : {-1e-9, -3.0, -1e9, -std::numeric_limits<double>::infinity(),
                         std::numeric_limits<double>::quiet_NaN()}) {
    const ReferencePoint p = ref.at(t);
    EXPECT_EQ(p.state, start.state);
    EXPECT_EQ(p.segment, Segment::straight);
    EXPECT_EQ(p.state(v), 1.0);
  }
  EXPECT_EQ(ref.at(-3.0).time_s, -3.0);  // the time asked for, not the clamped one

  const ReferencePoint end = ref.at(ref.duration_s());
  EXPECT_EQ(end.state(v), 1.0);  // still driving at the last instant
  for (const double t : {ref.duration_s() + 1e-9, ref.duration_s() + 60.0,
                         std::numeric_limits<double>::infinity()}) {
    const ReferencePoint p = ref.at(t);
    EXPECT_EQ(p.state(v), 0.0);
    EXPECT_EQ(p.segment, Segment::curve);
    EXPECT_EQ(p.time_s, t);
    for (int i = 0; i < model::state::v; ++i) EXPECT_EQ(p.state(i), end.state(i));
  }
  EXPECT_EQ(ref.curvature_at(-1.0), 0.0);
  EXPECT_EQ(ref.curvature_at(ref.duration_s() + 1.0), 0.0);
}

TEST(Figure8Reference, SamplingNeitherAllocatesNorReturnsNonFiniteValues) {
  Figure8Options options;
  options.laps = 3;
  const Figure8Reference ref(options, model::VehicleConstants{});
  const Reference& base = ref;
  bool all_finite = true;
  const long allocations = furrow::testing::allocations_during([&] {
    for (double t = -10.0; t < ref.duration_s() + 10.0; t += 0.0731) {
      all_finite = all_finite && base.at(t).state.allFinite();
    }
    all_finite = all_finite && base.at(std::numeric_limits<double>::quiet_NaN()).state.allFinite();
  });
  EXPECT_EQ(allocations, 0);
  EXPECT_TRUE(all_finite);
}

TEST(Figure8Reference, RejectsInvalidOptionsNamingTheFieldAndTheBound) {
  const model::VehicleConstants constants;
  auto error_of = [&](auto edit) {
    Figure8Options options;
    edit(options);
    return Figure8Reference::create(options, constants).error();
  };
  EXPECT_EQ(error_of([](Figure8Options& o) { o.speed_mps = 0.0; }),
            "Figure8Options.speed_mps must be a finite number > 0, got 0");
  EXPECT_EQ(error_of([](Figure8Options& o) { o.straight_length_m = -1.0; }),
            "Figure8Options.straight_length_m must be a finite number > 0, got -1");
  EXPECT_EQ(error_of([](Figure8Options& o) { o.laps = 0; }),
            "Figure8Options.laps must be >= 1, got 0");
  EXPECT_EQ(error_of([](Figure8Options& o) { o.start_y_m = std::nan(""); }),
            "Figure8Options.start_y_m must be finite, got nan");
  EXPECT_EQ(error_of([](Figure8Options& o) { o.trailer_step_s = 0.5; }),
            "Figure8Options.trailer_step_s must be <= 0.1, got 0.5");
  EXPECT_EQ(error_of([](Figure8Options& o) { o.curve_radius_m = 1.0; }),
            "Figure8Options.curve_radius_m must exceed the trailer distance L^i = 1.3 m "
            "(a towed trailer cannot follow a tighter circle), got 1");
  Figure8Options tight;
  tight.curve_radius_m = 2.0;
  EXPECT_EQ(Figure8Reference::create(
                tight, model::VehicleConstants{.hitch_layout = model::HitchLayout::drawbar})
                .error(),
            "Figure8Options.curve_radius_m must exceed the trailer distance L^d + L^i = 2.4 m "
            "(a towed trailer cannot follow a tighter circle), got 2");
  EXPECT_EQ(error_of([](Figure8Options& o) { o.laps = 1000; }),
            "Figure8Options: laps * lap duration / trailer_step_s = 9.06692e+06 trailer samples "
            "exceeds the limit of 5e+06; use fewer laps or a larger trailer_step_s");
  model::VehicleConstants broken;
  broken.trailer_length_m = -1.0;
  EXPECT_EQ(Figure8Reference::create(Figure8Options{}, broken).error(),
            "VehicleConstants.hitch_offset_m and trailer_length_m must be finite and >= 0 with a "
            "sum > 0, got 1.1 and -1");

  Figure8Options bad;
  bad.speed_mps = -2.0;
  try {
    Figure8Reference ref(bad, constants);
    FAIL() << "constructor accepted speed_mps = -2";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "Figure8Options.speed_mps must be a finite number > 0, got -2");
  }
  EXPECT_TRUE(Figure8Reference::create(Figure8Options{}, constants).is_ok());
}

// Negative control: the counter this file relies on sees a dynamic Eigen temporary, the
// regression a tick path is most likely to bring, so the tests above can fail.
TEST(Figure8ReferenceNegativeControl, TheCounterSeesAnEigenTemporary) {
  EXPECT_GT(::furrow::testing::allocations_of_an_eigen_temporary(), 0);
}

}  // namespace
}  // namespace furrow::reference
