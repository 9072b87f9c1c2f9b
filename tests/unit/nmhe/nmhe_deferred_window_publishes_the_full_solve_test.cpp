// The split feedback (qp.defer_window: the feedback solves the newest node only, the next
// preparation completes the window) publishes what the unsplit feedback publishes: two NMHEs on
// the same measurements of a wet slalom with a GNSS dropout and a burst of outliers (so that the
// newest terms' weights change, the gate refuses fixes and the window restarts) give the same
// estimate, status, KKT residual and cost at every tick, and after every preparation the same
// window. The deferral is taken on every tick of the default link_yaw model, and never where it
// would not be exact (an interval-wise drawbar angle with its bounds on the inputs). A window
// whose acceptance test fails after its node N was published goes to the backend in the
// preparation, and the runs continue from the same window.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "nmhe_sim_drive.hpp"

namespace furrow::nmhe {
namespace {

struct Comparison {
  int ticks = 0;
  int deferred = 0;  ///< Feedbacks that left the window pending.
  int status_mismatches = 0;
  double estimate_gap = 0.0;  ///< Largest |difference| of a published state or parameter.
  double window_gap = 0.0;    ///< Largest |difference| of the iterates after prepare().
  double kkt_gap = 0.0;
  double worst_kkt = 0.0;  ///< The split run's KKT residual, each window once completed.
  double cost_gap = 0.0;   ///< Relative.
  long late_corrections = 0;
};

double gap(const runtime::Estimate& a, const runtime::Estimate& b) {
  return std::max((a.state - b.state).cwiseAbs().maxCoeff(),
                  (a.parameters - b.parameters).cwiseAbs().maxCoeff());
}

double window_gap(const ocp::ShootingTrajectory& a, const ocp::ShootingTrajectory& b) {
  double worst = 0.0;
  for (std::size_t k = 0; k < a.x.size(); ++k) {
    worst = std::max(worst, (a.x[k] - b.x[k]).cwiseAbs().maxCoeff());
  }
  for (std::size_t k = 0; k < a.u.size(); ++k) {
    worst = std::max(worst, (a.u[k] - b.u[k]).cwiseAbs().maxCoeff());
  }
  return worst;
}

runtime::ParameterSet faulty_wet_slalom() {
  runtime::ParameterSet sim = testing::wet_ground_parameters(10.0);
  sim.set("gnss.dropouts", std::vector<runtime::ParameterSet>{
                               testing::table({{"start_s", 20.0}, {"duration_s", 5.0}})});
  sim.set("gnss.outliers", std::vector<runtime::ParameterSet>{testing::table(
                               {{"start_s", 35.0}, {"duration_s", 1.0}, {"offset_m", 1.0}})});
  return sim;
}

/// `split` (qp.defer_window on) against `unsplit` (off) over `ticks` periods of the slalom;
/// `offset_tick` >= 0 moves the unsplit run's tractor fix there by 1 cm (a negative control).
Comparison compare(NmheOptions options, int ticks, int offset_tick = -1) {
  options.qp_defer_window = true;
  Nmhe split(options, model::VehicleConstants{});
  options.qp_defer_window = false;
  Nmhe unsplit(options, model::VehicleConstants{});
  static const testing::StartPose start;
  sim::SimulatedVehicle vehicle;
  Comparison c;
  if (!vehicle.configure(faulty_wet_slalom(), testing::drive_context(start, 3))) return c;
  if (!vehicle.activate()) return c;
  runtime::Measurement measurement;
  runtime::Estimate split_estimate, unsplit_estimate;
  for (int k = 0; k < ticks; ++k) {
    const double time_s = 0.2 * k;
    (void)vehicle.read(time_s, measurement);
    const runtime::TickStatus a = split.feedback(measurement, split_estimate);
    if (k == offset_tick) measurement.values(model::output::xt) += 0.01;
    const runtime::TickStatus b = unsplit.feedback(measurement, unsplit_estimate);
    c.deferred += split.solver().window_pending() ? 1 : 0;
    c.status_mismatches += a.code != b.code || a.message != b.message ? 1 : 0;
    c.estimate_gap = std::max(c.estimate_gap, gap(split_estimate, unsplit_estimate));
    (void)vehicle.write(testing::slalom_command(time_s));
    (void)split.prepare();
    (void)unsplit.prepare();
    c.window_gap =
        std::max(c.window_gap, window_gap(split.solver().iterate(), unsplit.solver().iterate()));
    c.worst_kkt = std::max(c.worst_kkt, split.counters().kkt_residual);
    c.kkt_gap = std::max(c.kkt_gap,
                         std::abs(split.counters().kkt_residual - unsplit.counters().kkt_residual));
    const double cost = std::abs(unsplit.counters().cost);
    c.cost_gap = std::max(c.cost_gap, std::abs(split.counters().cost - unsplit.counters().cost) /
                                          std::max(1.0, cost));
    ++c.ticks;
  }
  c.late_corrections = split.solver().late_corrections();
  return c;
}

void print(const char* name, const Comparison& c) {
  std::printf(
      "%s: %d ticks, %d deferred, %d status mismatches, gaps: estimate %.3g, window %.3g, kkt "
      "%.3g, cost %.3g; worst KKT residual %.3g; late corrections %ld\n",
      name, c.ticks, c.deferred, c.status_mismatches, c.estimate_gap, c.window_gap, c.kkt_gap,
      c.cost_gap, c.worst_kkt, c.late_corrections);
}

// Both feedbacks run the same operations on node N and interval N-1 in the same order, so the
// published estimates agree to the last bit; 1e-12 leaves room for nothing but rounding.
constexpr double kRounding = 1e-12;

TEST(NmheDeferredWindowPublishesTheFullSolve, ThroughDropoutOutliersAndRestarts) {
  const Comparison c = compare(NmheOptions{}, 250);
  print("link_yaw", c);
  ASSERT_EQ(c.ticks, 250);
  // Every feedback returns before its window is complete, those whose newest terms changed
  // their weights (the first of a window, a lost or refused fix) too: they refactorise first.
  EXPECT_EQ(c.deferred, 250);
  EXPECT_LE(c.worst_kkt, NmheOptions{}.qp_tolerance);
  EXPECT_EQ(c.status_mismatches, 0);
  EXPECT_LE(c.estimate_gap, kRounding);
  EXPECT_LE(c.window_gap, kRounding);
  EXPECT_LE(c.kkt_gap, kRounding);
  EXPECT_LE(c.cost_gap, kRounding);
  EXPECT_EQ(c.late_corrections, 0);
}

TEST(NmheDeferredWindowPublishesTheFullSolve, TheWindowConstantDrawbarAngleToo) {
  NmheOptions options;
  options.drawbar_model = DrawbarModel::window_constant;
  const Comparison c = compare(options, 150);
  print("window_constant", c);
  ASSERT_EQ(c.ticks, 150);
  EXPECT_EQ(c.deferred, 150);
  EXPECT_EQ(c.status_mismatches, 0);
  EXPECT_LE(c.estimate_gap, kRounding);
  EXPECT_LE(c.window_gap, kRounding);
}

TEST(NmheDeferredWindowPublishesTheFullSolve, NeverDefersWithBoundedInputs) {
  // The per-interval drawbar angle is a bounded input: an active bound on an older interval
  // would change node N, so the feedback completes the window itself.
  NmheOptions options;
  options.drawbar_model = DrawbarModel::per_interval;
  const Comparison c = compare(options, 150);
  print("per_interval", c);
  ASSERT_EQ(c.ticks, 150);
  EXPECT_EQ(c.deferred, 0);
  EXPECT_LE(c.estimate_gap, kRounding);
  EXPECT_LE(c.window_gap, kRounding);
}

TEST(NmheDeferredWindowPublishesTheFullSolve, AFailedAcceptanceTestHandsTheWindowToTheBackend) {
  // A tolerance below the recursion's rounding (KKT residuals ~1e-13 .. 1e-11) fails the
  // acceptance test of every window but the first (one measured node): the unsplit feedback
  // then publishes the backend's node N and its status (the interior point's iteration limit
  // at this tolerance), the split one has published the recursion's, and its completion hands
  // the same QP to the backend, whose window both runs then continue from.
  NmheOptions options;
  options.qp_tolerance = 1e-14;
  const Comparison c = compare(options, 60);
  print("late corrections", c);
  ASSERT_EQ(c.ticks, 60);
  EXPECT_EQ(c.deferred, 60);
  EXPECT_EQ(c.late_corrections, 59);
  EXPECT_LE(c.window_gap, kRounding);
  // The published node N: the recursion's against the interior point's, to the latter's
  // accuracy (measured 7e-13).
  EXPECT_LE(c.estimate_gap, 1e-9);
}

TEST(NmheDeferredWindowPublishesTheFullSolveNegativeControl, ACentimetreOnOneFixIsSeen) {
  const Comparison c = compare(NmheOptions{}, 80, 60);
  print("negative control", c);
  ASSERT_EQ(c.ticks, 80);
  EXPECT_GT(c.estimate_gap, 1e-4);
  EXPECT_GT(c.window_gap, 1e-4);
}

}  // namespace
}  // namespace furrow::nmhe
