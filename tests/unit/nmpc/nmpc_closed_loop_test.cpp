// The nmpc controller in closed loop with the pure kinematic model (the plant's traction
// differs from what the controller assumes): it tracks a circle, starts from standstill, and
// recovers when the estimate jumps.

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <vector>

#include "closed_loop.hpp"

namespace furrow::nmpc {
namespace {

using runtime::defaults;
using testing::CircleReference;
using testing::ClosedLoop;
using testing::count_failed;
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
  ClosedLoop loop(circle, defaults(NmpcController::schema()), kPlantTraction, kAssumedTraction);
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
  // Measured 0.19 m (tractor) and 0.17 m (trailer): the plant runs 5 % slower and turns 10 %
  // less than predicted, which the controller only sees as a growing error. The paper reports
  // 0.33 m / 0.25 m on curves on the real vehicle; 0.25 m leaves a margin over our measurement
  // and fails at once if traction, bounds or the reference window were mishandled.
  EXPECT_LT(tractor_mean, 0.25);
  EXPECT_LT(trailer_mean, 0.25);
}

struct CircleRun {
  std::vector<TickRecord> records;
  double mean_qp_iterations = 0.0;  ///< Over ticks 50 on (settled).
  int prepared_ticks = 0;           ///< Of ticks 50 on: the prepared active set's step.
};

CircleRun run_circle(bool warm_start) {
  const CircleReference circle(8.0, 1.0);
  runtime::ParameterSet parameters = defaults(NmpcController::schema());
  parameters.set("qp.warm_start", warm_start);
  ClosedLoop loop(circle, parameters, kPlantTraction, kAssumedTraction);
  EXPECT_TRUE(loop.status_message.empty()) << loop.status_message;
  loop.state = circle.at(0.0).state;
  loop.command.input << std::atan(1.4 / 8.0), 0.0, 62.5;
  CircleRun run;
  int iterations = 0;
  for (int tick = 0; tick < 150; ++tick) {
    run.records.push_back(loop.run(1).front());
    if (tick < 50) continue;
    iterations += loop.controller.last_result().iterations;
    if (loop.controller.last_result().path == ocp::FeedbackPath::prepared_active_set) {
      ++run.prepared_ticks;
    }
  }
  run.mean_qp_iterations = iterations / 100.0;
  return run;
}

// Once settled every tick keeps the last active set: the prepared step answers it without a
// backend iteration, whether the backend would start warm or cold (the backend's warm start is
// rti_warm_start_test's).
TEST(NmpcClosedLoop, WarmAndColdStartedQpsSteerAlikeAndSettledTicksTakeThePreparedStep) {
  const CircleRun warm = run_circle(true);
  const CircleRun cold = run_circle(false);
  ASSERT_EQ(count_failed(warm.records), 0);
  ASSERT_EQ(count_failed(cold.records), 0);
  // Both solve every QP to the KKT tolerance 1e-6, so the commands differ by the solution's
  // sensitivity to that residual (measured < 1e-6 rad and %); 1e-4 keeps a margin and is far
  // below any input change the warm start could cause by a wrong multiplier (> 1e-2).
  double largest = 0.0;
  for (std::size_t i = 0; i < warm.records.size(); ++i) {
    largest =
        std::max(largest, (warm.records[i].input - cold.records[i].input).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(largest, 1e-4);
  std::cout << "circle, settled ticks on the prepared step: warm " << warm.prepared_ticks
            << ", cold " << cold.prepared_ticks << "\n";
  EXPECT_EQ(warm.prepared_ticks, 100);
  EXPECT_EQ(cold.prepared_ticks, 100);
  EXPECT_EQ(warm.mean_qp_iterations, 0.0);
}

TEST(NmpcClosedLoop, StartsFromStandstillAndReachesTheReferenceSpeed) {
  const StraightReference line(1.0);
  ClosedLoop loop(line, defaults(NmpcController::schema()), kPlantTraction, kAssumedTraction);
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
  // With the paper's R on the HP rate (7 per %^2 against 2 per m^2 of position error) the
  // controller opens the hydrostat gently: measured 5.4 % after 1 s, 0.78 m/s and a 2.6 m lag
  // on a reference that left at 1 m/s at t = 0. Asserted: it moves, speeds up towards the
  // reference speed, and the lag stays bounded (a controller that stalls lags by 30-40 m).
  EXPECT_GT(records.back().state(model::state::v), 0.7);
  EXPECT_LT(tractor_mean, 3.5);
}

TEST(NmpcClosedLoop, RebuildsTheGuessWhenTheEstimateJumpsAndConvergesAgain) {
  const StraightReference line(1.0);
  ClosedLoop loop(line, defaults(NmpcController::schema()), kPlantTraction, kAssumedTraction);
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
  const double before =
      mean_of(std::vector<TickRecord>(records.begin() + 25, records.begin() + jump_tick), 0,
              &TickRecord::tractor_error_m);
  const double settled = mean_of(records, 200, &TickRecord::tractor_error_m);
  std::cout << "jump: tractor mean before " << before << " m, 30..40 s after the jump " << settled
            << " m\n";
  // After the jump it returns to the slip-induced lag it has on the straight (measured
  // 0.25 m 30 s later), far below the 2 m jump.
  EXPECT_LT(settled, 0.3);
}

}  // namespace
}  // namespace furrow::nmpc
