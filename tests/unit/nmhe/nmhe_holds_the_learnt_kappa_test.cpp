// A curve on wet ground (mu 0.8, kappa and eta 0.7) teaches the NMHE kappa; when the curve
// unwinds into a straight, kappa's excitation falls and the arrival cost holds it (docs/nmhe.md
// "Arrival cost"). It is held at what the curve taught (arrival.hold_memory_s: an
// excitation-weighted mean of the window's estimates since the ground last changed), not at
// the last window's value: that window saw the exit, whose fading steering says least about
// kappa. Negative control: a memory of 0.01 s holds the last window's value, which is much
// further from the truth.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "nmhe_sim_drive.hpp"

namespace furrow::nmhe {
namespace {

constexpr double kWetFromS = 5.0;
constexpr double kStraightFromS = 45.0;
constexpr int kTicks = 375;  // 75 s: 40 s of wet curve, 30 s straight.

/// A left curve (tractor 0.3 rad, trailer 0.15 rad) from the start, unwound over 1 s into a
/// straight at kStraightFromS; HP for 1 m/s.
runtime::Command curve_then_straight(double time_s) {
  const double unwound = std::clamp(time_s - kStraightFromS, 0.0, 1.0);
  runtime::Command command;
  command.input(model::input::delta_t) = 0.3 * (1.0 - unwound);
  command.input(model::input::delta_i) = 0.15 * (1.0 - unwound);
  command.input(model::input::hp) = 62.5;
  return command;
}

struct KappaErrors {
  double curve = 0.0;     ///< Mean |kappa - truth| over the curve, 10 s after the step on.
  double straight = 0.0;  ///< The same over the straight, 5 s after the unwinding on.
  double worst_straight = 0.0;
};

KappaErrors kappa_errors(const NmheOptions& options) {
  Nmhe nmhe(options, model::VehicleConstants{});
  const auto records = testing::drive_with(nmhe, testing::wet_ground_parameters(kWetFromS), kTicks,
                                           curve_then_straight);
  EXPECT_EQ(records.size(), static_cast<std::size_t>(kTicks));
  KappaErrors e;
  int curve = 0;
  int straight = 0;
  for (const auto& r : records) {
    const double error = std::abs(r.estimate.parameters(model::param::kappa) -
                                  r.truth.parameters(model::param::kappa));
    if (r.time_s >= kWetFromS + 10.0 && r.time_s < kStraightFromS) {
      e.curve += error;
      ++curve;
    } else if (r.time_s >= kStraightFromS + 5.0 - 1e-9) {
      e.straight += error;
      e.worst_straight = std::max(e.worst_straight, error);
      ++straight;
    }
  }
  EXPECT_EQ(curve, 150);
  EXPECT_EQ(straight, 125);
  e.curve /= std::max(curve, 1);
  e.straight /= std::max(straight, 1);
  return e;
}

TEST(NmheHoldsTheLearntKappa, OnTheStraightAtWhatTheCurveTaught) {
  const KappaErrors e = kappa_errors(NmheOptions{});
  std::printf("|kappa - truth|: curve mean %.4f, straight mean %.4f (worst %.4f)\n", e.curve,
              e.straight, e.worst_straight);
  // Measured: curve 0.14, straight 0.11 (the curve's own bias, docs/nmhe.md "Honest
  // limits"); the hold adds nothing to it.
  EXPECT_LT(e.straight, e.curve + 0.02);
  EXPECT_LT(e.worst_straight, 0.2);
}

TEST(NmheHoldsTheLearntKappa, TheLastWindowsValueIsFurtherFromTheTruth) {
  NmheOptions last_window;
  last_window.hold_memory_s = 0.01;  // The mean forgets everything but the newest window.
  const KappaErrors held_last = kappa_errors(last_window);
  const KappaErrors held_learnt = kappa_errors(NmheOptions{});
  std::printf("straight, held at the last window's value: mean |kappa - truth| %.4f\n",
              held_last.straight);
  // Measured 0.30 against 0.11.
  EXPECT_GT(held_last.straight, held_learnt.straight + 0.1);
}

}  // namespace
}  // namespace furrow::nmhe
