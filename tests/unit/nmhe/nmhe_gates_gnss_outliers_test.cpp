// The NMHE's innovation gate: a GNSS fix that the window's prediction cannot explain (a 2 m
// outlier burst) is refused, counted and reported as a degraded tick, so no burst moves the
// estimate by more than 0.3 m; plausible fixes are all kept; without the gate the same burst
// drags the estimate along (the negative control); a 3 s burst, longer than the window, is
// refused whole; a lasting jump of the fixes restarts the window from them after
// gating.reinitialise_after_rejections refusals that agree with each other.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "nmhe_sim_drive.hpp"

namespace furrow::nmhe {
namespace {

using testing::position_error_m;
using testing::worst_between;

/// The slalom on dry ground with `offset_m` added to every GNSS coordinate from 30 s for
/// `duration_s` (0: no burst).
runtime::ParameterSet ground_with_burst(double offset_m, double duration_s) {
  runtime::ParameterSet sim;
  if (duration_s > 0.0) {
    sim.set("gnss.outliers",
            std::vector<runtime::ParameterSet>{testing::table(
                {{"start_s", 30.0}, {"duration_s", duration_s}, {"offset_m", offset_m}})});
  }
  return sim;
}

TEST(NmheGatesGnssOutliers, RefusesATwoMetreBurstAndCountsIt) {
  Nmhe nmhe(NmheOptions{}, model::VehicleConstants{});
  const auto records = testing::drive(nmhe, ground_with_burst(2.0, 1.0), 250);
  ASSERT_EQ(records.size(), 250u);
  int degraded = 0;
  for (const auto& r : records) {
    if (r.time_s >= 30.0 - 1e-9 && r.time_s < 31.0 - 1e-9) {
      EXPECT_EQ(r.status.code, runtime::TickCode::degraded) << "t = " << r.time_s;
      EXPECT_EQ(std::string(r.status.message), "nmhe gnss rejected by innovation gate");
      ++degraded;
    }
  }
  const double burst = worst_between(records, 30.0, 34.0);
  std::printf("2 m burst: worst position error %.3f m over 30-34 s, %ld fixes refused\n", burst,
              nmhe.counters().rejected_gnss);
  // The burst's five fixes (1 s at 0.2 s), no more; the estimate dead-reckons through them.
  // Measured worst error 0.04 m; the bound is 0.3 m.
  EXPECT_EQ(degraded, 5);
  EXPECT_EQ(nmhe.counters().rejected_gnss, 5);
  EXPECT_EQ(nmhe.counters().reinitialisations, 0);
  EXPECT_LT(burst, 0.3);
}

TEST(NmheGatesGnssOutliers, KeepsEveryPlausibleFix) {
  // Negative control of the gate's other side: over 50 s of the paper's noise (0.03 m) on a
  // slalom, with a traction step, no fix is refused.
  Nmhe nmhe(NmheOptions{}, model::VehicleConstants{});
  const auto records = testing::drive(nmhe, testing::wet_ground_parameters(20.0), 250);
  ASSERT_EQ(records.size(), 250u);
  EXPECT_EQ(nmhe.counters().rejected_gnss, 0);
  EXPECT_EQ(nmhe.counters().gnss_used, 1);
}

TEST(NmheGatesGnssOutliers, WithoutTheGateTheBurstMovesTheEstimate) {
  NmheOptions options;
  options.gating_enabled = false;
  Nmhe nmhe(options, model::VehicleConstants{});
  const auto records = testing::drive(nmhe, ground_with_burst(2.0, 1.0), 250);
  const double burst = worst_between(records, 30.0, 34.0);
  std::printf("2 m burst without the gate: worst position error %.3f m\n", burst);
  // Measured 2.6 m: the window follows the offset fixes.
  EXPECT_GT(burst, 1.0);
  EXPECT_EQ(nmhe.counters().rejected_gnss, 0);
}

TEST(NmheGatesGnssOutliers, ALastingJumpRestartsTheWindowFromTheFixes) {
  // The receiver settles 2 m away for 20 s: after 25 agreeing refusals (5 s) the window restarts
  // from the fix, keeping heading, speed and traction, and follows the new solution.
  Nmhe nmhe(NmheOptions{}, model::VehicleConstants{});
  const auto records = testing::drive(nmhe, ground_with_burst(2.0, 20.0), 250);
  EXPECT_EQ(nmhe.counters().reinitialisations, 1);
  EXPECT_EQ(nmhe.counters().rejected_gnss, 25);
  double worst_offset_error = 0.0;  // Against the shifted fixes, 5-20 s after the jump.
  for (const auto& r : records) {
    if (r.time_s < 35.0 || r.time_s >= 50.0) continue;
    namespace st = model::state;
    const double dx = r.estimate.state(st::xt) - (r.truth.state(st::xt) + 2.0);
    const double dy = r.estimate.state(st::yt) - (r.truth.state(st::yt) + 2.0);
    worst_offset_error = std::max(worst_offset_error, std::hypot(dx, dy));
  }
  std::printf("lasting 2 m jump: worst error against the new solution %.3f m\n",
              worst_offset_error);
  EXPECT_LT(worst_offset_error, 0.12);
}

TEST(NmheGatesGnssOutliers, ABurstLongerThanTheWindowIsRefusedWhole) {
  // 3 s of 2 m outliers: longer than the 3 s window, shorter than the 5 s a jump must last.
  Nmhe nmhe(NmheOptions{}, model::VehicleConstants{});
  const auto records = testing::drive(nmhe, ground_with_burst(2.0, 3.0), 250);
  EXPECT_EQ(nmhe.counters().reinitialisations, 0);
  EXPECT_EQ(nmhe.counters().rejected_gnss, 15);
  const double worst_m = worst_between(records, 20.0, 50.0);
  std::printf("3 s burst: worst position error %.3f m\n", worst_m);
  EXPECT_LT(worst_m, 0.3);
  // Negative control: the former rule, a restart after any ten refusals in a row, follows the
  // burst (and then jumps back when it ends).
  NmheOptions former;
  former.gate_restart_after_rejections = 10;
  former.gate_restart_consistency_m = 100.0;
  Nmhe following(former, model::VehicleConstants{});
  const auto followed = testing::drive(following, ground_with_burst(2.0, 3.0), 250);
  EXPECT_GE(following.counters().reinitialisations, 1);
  EXPECT_GT(worst_between(followed, 20.0, 50.0), 1.5);
}

}  // namespace
}  // namespace furrow::nmhe
