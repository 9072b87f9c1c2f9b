// On a straight line kappa and eta do not act on any output (no steering), so the window's data
// cannot say where they are: the NMHE holds what it learnt on the slalom before (the arrival
// cost stops forgetting them, docs/nmhe.md "Arrival cost"), instead of letting them drift towards
// a bound. Negative control: the paper's constant D_update (0.25 per period, no hold) lets them
// wander on the same straight.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "nmhe_sim_drive.hpp"

namespace furrow::nmhe {
namespace {

constexpr double kStraightFromS = 40.0;
constexpr int kTicks = 350;  // 70 s: 40 s of slalom, 30 s (150 ticks) straight.

/// The slalom until kStraightFromS, then both steering angles at 0 and the same hydrostat.
runtime::Command slalom_then_straight(double time_s) {
  runtime::Command command = testing::slalom_command(time_s);
  if (time_s >= kStraightFromS) {
    command.input(model::input::delta_t) = 0.0;
    command.input(model::input::delta_i) = 0.0;
  }
  return command;
}

struct Drift {
  double kappa = 0.0;  ///< Largest |kappa(t) - kappa(start)| over the straight.
  double eta = 0.0;
};

/// From 3 s into the straight (the steering actuators take up to 1 s to centre and the window
/// 3 s to leave the slalom) to its end: 135 ticks.
Drift drift_on_the_straight(const NmheOptions& options) {
  Nmhe nmhe(options, model::VehicleConstants{});
  const auto records =
      testing::drive_with(nmhe, testing::wet_ground_parameters(10.0), kTicks, slalom_then_straight);
  EXPECT_EQ(records.size(), static_cast<std::size_t>(kTicks));
  Drift drift;
  const runtime::Estimate* start = nullptr;
  for (const auto& r : records) {
    if (r.time_s < kStraightFromS + 3.0 - 1e-9) continue;
    if (!start) start = &r.estimate;
    drift.kappa = std::max(drift.kappa, std::abs(r.estimate.parameters(model::param::kappa) -
                                                 start->parameters(model::param::kappa)));
    drift.eta = std::max(drift.eta, std::abs(r.estimate.parameters(model::param::eta) -
                                             start->parameters(model::param::eta)));
  }
  return drift;
}

TEST(NmheHoldsTractionOnStraights, KappaAndEtaStayWhereTheSlalomLeftThem) {
  const Drift held = drift_on_the_straight(NmheOptions{});
  std::printf("straight, 135 ticks: kappa moves %.4f, eta %.4f\n", held.kappa, held.eta);
  // Measured 0.000 / 0.000 (the bound leaves room for the window's linearisation).
  EXPECT_LT(held.kappa, 0.02);
  EXPECT_LT(held.eta, 0.02);
}

TEST(NmheHoldsTractionOnStraights, ThePapersConstantForgettingLetsThemWander) {
  NmheOptions paper;
  paper.hold_unexcited = false;
  paper.d_update = {10.0, 10.0, 0.1, 10.0, 10.0, 0.1, 0.25, 0.25, 0.25, 1.0, 1.0};
  const Drift wandering = drift_on_the_straight(paper);
  std::printf("straight, paper's D_update: kappa moves %.4f, eta %.4f\n", wandering.kappa,
              wandering.eta);
  EXPECT_GT(std::max(wandering.kappa, wandering.eta), 0.1);
}

}  // namespace
}  // namespace furrow::nmhe
