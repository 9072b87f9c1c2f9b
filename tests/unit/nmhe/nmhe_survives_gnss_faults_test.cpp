// A 5 s GNSS dropout (the GNSS residuals drop out of the cost through zero weights) and a 1 s
// burst of 1 m outliers (refused by the innovation gate) do not make the NMHE diverge: every
// estimate stays finite and within its bounds, the position error stays bounded through the
// dropout, and the estimate comes back to the truth once the faults end.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "nmhe_sim_drive.hpp"

namespace furrow::nmhe {
namespace {

using testing::position_error_m;
using testing::worst_between;

TEST(NmheSurvivesGnssFaults, FiveSecondDropoutAndOutlierBurstStayBoundedAndRecover) {
  runtime::ParameterSet sim = testing::wet_ground_parameters(10.0);
  sim.set("gnss.dropouts", std::vector<runtime::ParameterSet>{
                               testing::table({{"start_s", 20.0}, {"duration_s", 5.0}})});
  sim.set("gnss.outliers", std::vector<runtime::ParameterSet>{testing::table(
                               {{"start_s", 35.0}, {"duration_s", 1.0}, {"offset_m", 1.0}})});
  Nmhe nmhe(NmheOptions{}, model::VehicleConstants{});
  const auto records = testing::drive(nmhe, sim, 250);
  ASSERT_EQ(records.size(), 250u);
  int failed = 0;
  int dropout_ticks = 0;
  for (const auto& r : records) {
    failed += r.status.code == runtime::TickCode::failed;
    dropout_ticks += !r.gnss_valid;
    ASSERT_TRUE(testing::within_bounds(r.estimate, NmheOptions{}.drawbar_limit_rad))
        << "t = " << r.time_s;
  }
  EXPECT_EQ(failed, 0);
  EXPECT_EQ(dropout_ticks, 25);
  const double before = worst_between(records, 15.0, 20.0);
  const double dropout = worst_between(records, 20.0, 25.0);
  const double after_dropout = worst_between(records, 28.0, 35.0);
  const double outliers = worst_between(records, 35.0, 36.0);
  const double after_outliers = worst_between(records, 40.0, 50.0);
  std::printf(
      "worst position error: before %.3f, dropout %.3f, after %.3f, outliers %.3f, "
      "after %.3f m\n",
      before, dropout, after_dropout, outliers, after_outliers);
  // Measured: 0.060 / 0.46 / 0.073 / 0.030 / 0.063 m. During the dropout the positions are
  // dead-reckoned on the model with the heading and traction the arrival cost holds (it stops
  // forgetting once fewer than half the window's nodes hold a fix); 3 s after the fix returns
  // the error is back at the GNSS-noise level. The innovation gate refuses the burst's five
  // fixes, so the estimate does not follow the 1 m offset.
  EXPECT_LT(before, 0.12);
  EXPECT_LT(dropout, 0.6);
  EXPECT_LT(after_dropout, 0.12);
  EXPECT_LT(outliers, 0.12);
  EXPECT_EQ(nmhe.counters().rejected_gnss, 5);
  EXPECT_LT(after_outliers, 0.12);
}

}  // namespace
}  // namespace furrow::nmhe
