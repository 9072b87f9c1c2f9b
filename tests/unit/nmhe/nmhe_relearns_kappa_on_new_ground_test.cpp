// On a steady curve the ground changes at 5 s (mu, kappa, eta 1 -> 0.8 / 0.7 / 0.7). With
// arrival.relearn_variance = 0.01 (configs/nmhe_nmpc.toml) the NMHE sees the change in mu
// within a few periods and opens the prior of kappa and eta (docs/nmhe.md "Arrival cost", "New
// ground"), so the curve's data re-learn kappa within 10 s instead of at the arrival cost's
// random walk of 1e-4 per period. Negative control: the plugin's default 0 (the prior kept)
// leaves kappa far off.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "nmhe_sim_drive.hpp"

namespace furrow::nmhe {
namespace {

constexpr double kStepS = 5.0;
constexpr int kTicks = 225;  // 45 s.

/// mu, kappa, eta 1 -> mu / 0.7 / 0.7 at kStepS.
runtime::ParameterSet step_to(double mu) {
  runtime::ParameterSet parameters;
  parameters.set("traction.mode", std::string("steps"));
  parameters.set("traction.steps",
                 std::vector<runtime::ParameterSet>{testing::table(
                     {{"start_s", kStepS}, {"mu", mu}, {"kappa", 0.7}, {"eta", 0.7}})});
  return parameters;
}

/// A left curve, tractor 0.3 rad, trailer 0.15 rad, at 1 m/s.
runtime::Command curve(double /*time_s*/) {
  runtime::Command command;
  command.input(model::input::delta_t) = 0.3;
  command.input(model::input::delta_i) = 0.15;
  command.input(model::input::hp) = 62.5;
  return command;
}

/// Mean |kappa - truth| from 10 s after the step to the end (150 ticks).
double settled_kappa_error(const NmheOptions& options) {
  Nmhe nmhe(options, model::VehicleConstants{});
  const auto records = testing::drive_with(nmhe, step_to(0.8), kTicks, curve);
  EXPECT_EQ(records.size(), static_cast<std::size_t>(kTicks));
  double sum = 0.0;
  int samples = 0;
  for (const auto& r : records) {
    if (r.time_s < kStepS + 10.0 - 1e-9) continue;
    EXPECT_NE(r.status.code, runtime::TickCode::failed) << "t = " << r.time_s;
    sum += std::abs(r.estimate.parameters(model::param::kappa) -
                    r.truth.parameters(model::param::kappa));
    ++samples;
  }
  EXPECT_EQ(samples, 150);
  return sum / std::max(samples, 1);
}

NmheOptions relearning() {
  NmheOptions options;
  options.relearn_variance = 0.01;
  return options;
}

TEST(NmheRelearnsKappaOnNewGround, WithinTenSecondsOfTheStep) {
  const double error = settled_kappa_error(relearning());
  std::printf("new ground (mu 1 -> 0.8): mean |kappa - truth| 10 s after the step %.4f\n", error);
  EXPECT_LT(error, 0.1);  // Measured 0.084.
}

TEST(NmheRelearnsKappaOnNewGround, NotWithThePriorKept) {
  const double slow = settled_kappa_error(NmheOptions{});
  const double relearnt = settled_kappa_error(relearning());
  std::printf("prior kept: mean |kappa - truth| 10 s after the step %.4f\n", slow);
  EXPECT_GT(slow, relearnt + 0.04);  // Measured 0.140.
}

}  // namespace
}  // namespace furrow::nmhe
