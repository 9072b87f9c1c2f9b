// The nmpc controller in closed loop with the pure kinematic model (the plant's traction
// differs from what the controller assumes): it tracks a circle, starts from standstill, and
// recovers when the estimate jumps.

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "closed_loop.hpp"

namespace furrow::nmpc {
namespace {

using testing::CircleReference;
using testing::ClosedLoop;
using testing::count_failed;
using testing::defaults_of;
using testing::mean_of;
using testing::StraightReference;
using testing::TickRecord;

// The controller assumes full traction; the plant slips a little in every channel.
const model::ParameterVector kPlantTraction =
    (model::ParameterVector() << 0.95, 0.9, 0.9, 0.0).finished();
const model::ParameterVector kAssumedTraction = model::full_traction(0.0);

void expect_inputs_within_bounds(const std::vector<TickRecord>& records) {
  const NmpcSettings bounds;
  for (const auto& r : records) {
    ASSERT_TRUE(r.input.allFinite()) << r.time_s;
    EXPECT_LE(std::abs(r.input(0)), bounds.tractor_steer_max_rad + 1e-9) << r.time_s;
    EXPECT_LE(std::abs(r.input(1)), bounds.trailer_steer_max_rad + 1e-9) << r.time_s;
    EXPECT_GE(r.input(2), bounds.hydrostat_min_pct - 1e-9) << r.time_s;
    EXPECT_LE(r.input(2), bounds.hydrostat_max_pct + 1e-9) << r.time_s;
  }
}

TEST(NmpcClosedLoop, TracksACircleWithMismatchedTraction) {
  const CircleReference circle(8.0, 1.0);
  ClosedLoop loop(circle, defaults_of(NmpcController::schema()), kPlantTraction, kAssumedTraction);
  ASSERT_TRUE(loop.status_message.empty()) << loop.status_message;
  loop.state = circle.at(0.0).state;
  loop.command.input << std::atan(1.4 / 8.0), 0.0, 62.5;
  const std::vector<TickRecord> records = loop.run(300);  // 60 s, 1.2 laps
  EXPECT_EQ(count_failed(records), 0);
  expect_inputs_within_bounds(records);
  const double tractor_mean = mean_of(records, 50, &TickRecord::tractor_error_m);
  const double trailer_mean = mean_of(records, 50, &TickRecord::trailer_error_m);
  std::cout << "circle: tractor mean " << tractor_mean << " m, trailer mean " << trailer_mean
            << " m\n";
  EXPECT_LT(tractor_mean, 0.10);
  EXPECT_LT(trailer_mean, 0.15);
}

TEST(NmpcClosedLoop, StartsFromStandstillAndReachesTheReferenceSpeed) {
  const StraightReference line(1.0);
  ClosedLoop loop(line, defaults_of(NmpcController::schema()), kPlantTraction, kAssumedTraction);
  ASSERT_TRUE(loop.status_message.empty()) << loop.status_message;
  loop.state = line.at(0.0).state;
  loop.state(model::state::v) = 0.0;
  const std::vector<TickRecord> records = loop.run(200);  // 40 s
  EXPECT_EQ(count_failed(records), 0);
  expect_inputs_within_bounds(records);
  EXPECT_EQ(loop.controller.reinitialisations(), 1) << "only the start needs a rollout";
  EXPECT_GT(records[5].input(2), 5.0) << "the hydrostat opens within a second";
  const double tractor_mean = mean_of(records, 150, &TickRecord::tractor_error_m);
  std::cout << "standstill: HP at 1 s " << records[5].input(2) << " %, tractor mean (30..40 s) "
            << tractor_mean << " m, speed " << records.back().state(6) << " m/s\n";
  EXPECT_LT(tractor_mean, 0.15);
}

TEST(NmpcClosedLoop, RebuildsTheGuessWhenTheEstimateJumpsAndConvergesAgain) {
  const StraightReference line(1.0);
  ClosedLoop loop(line, defaults_of(NmpcController::schema()), kPlantTraction, kAssumedTraction);
  ASSERT_TRUE(loop.status_message.empty()) << loop.status_message;
  loop.state = line.at(0.0).state;
  loop.command.input << 0.0, 0.0, 62.5;
  const int jump_tick = 50;
  long before_jump = 0;
  const std::vector<TickRecord> records = loop.run(250, [&](int tick, model::StateVector& x) {
    if (tick == jump_tick) {
      before_jump = loop.controller.reinitialisations();
      x(model::state::yt) += 2.0;  // the whole vehicle appears 2 m to the left
      x(model::state::yi) += 2.0;
    }
  });
  EXPECT_EQ(count_failed(records), 0);
  expect_inputs_within_bounds(records);
  EXPECT_EQ(before_jump, 1);
  EXPECT_EQ(loop.controller.reinitialisations(), 2) << "the jump, and nothing else, re-initialises";
  EXPECT_GT(records[jump_tick].tractor_error_m, 1.9);
  const double settled = mean_of(records, 200, &TickRecord::tractor_error_m);
  std::cout << "jump: tractor mean 30 s after the jump " << settled << " m\n";
  EXPECT_LT(settled, 0.15);
}

}  // namespace
}  // namespace furrow::nmpc
