// On a steady curve driven with the trailer's wheel straight the ground changes at 5 s (mu,
// kappa, eta 1 -> 0.8 / 0.7 / 0.7). The tractor's steering shows the new kappa; nothing shows
// eta (eq. (1)'s trailer term is eta delta^i with delta^i = 0), so the hold keeps it at what the
// old ground taught. With arrival.unexcited_eta_follows_kappa_s (3 s by default, docs/nmhe.md
// "Arrival cost") its prior relaxes towards the learnt kappa: both axles run on one ground.
// Negative control: 0 (off) leaves eta at the old ground's 1.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "nmhe_sim_drive.hpp"

namespace furrow::nmhe {
namespace {

constexpr double kStepS = 5.0;
constexpr int kTicks = 225;  // 45 s.

runtime::ParameterSet step_to_wet_ground() {
  runtime::ParameterSet parameters;
  parameters.set("traction.mode", std::string("steps"));
  parameters.set("traction.steps",
                 std::vector<runtime::ParameterSet>{testing::table(
                     {{"start_s", kStepS}, {"mu", 0.8}, {"kappa", 0.7}, {"eta", 0.7}})});
  return parameters;
}

/// A left curve, tractor 0.3 rad, the trailer's wheel straight, at 1 m/s.
runtime::Command curve_with_a_straight_trailer(double /*time_s*/) {
  runtime::Command command;
  command.input(model::input::delta_t) = 0.3;
  command.input(model::input::delta_i) = 0.0;
  command.input(model::input::hp) = 62.5;
  return command;
}

struct SettledErrors {
  double eta = 0.0;    ///< Mean |eta - truth| from 10 s after the step to the end.
  double kappa = 0.0;  ///< The same for kappa.
};

SettledErrors settled_errors(double follows_kappa_s) {
  NmheOptions options;
  options.relearn_variance = 0.01;  // configs/nmhe_nmpc.toml: kappa is re-learnt on new ground.
  options.unexcited_eta_follows_kappa_s = follows_kappa_s;
  Nmhe nmhe(options, model::VehicleConstants{});
  const auto records =
      testing::drive_with(nmhe, step_to_wet_ground(), kTicks, curve_with_a_straight_trailer);
  EXPECT_EQ(records.size(), static_cast<std::size_t>(kTicks));
  SettledErrors sum;
  int samples = 0;
  for (const auto& r : records) {
    if (r.time_s < kStepS + 10.0 - 1e-9) continue;
    EXPECT_NE(r.status.code, runtime::TickCode::failed) << "t = " << r.time_s;
    const auto error = [&](int p) {
      return std::abs(r.estimate.parameters(p) - r.truth.parameters(p));
    };
    sum.eta += error(model::param::eta);
    sum.kappa += error(model::param::kappa);
    ++samples;
  }
  EXPECT_EQ(samples, 150);
  const double n = std::max(samples, 1);
  return {sum.eta / n, sum.kappa / n};
}

// eta is as close to the truth as the learnt kappa it follows (which the curve's data re-learn
// within 0.1 of the truth in 10 s, nmhe_relearns_kappa_on_new_ground_test).
TEST(NmheLetsAnUnexcitedEtaFollowKappa, AsCloseToTheTruthAsTheLearntKappa) {
  const SettledErrors e = settled_errors(NmheOptions{}.unexcited_eta_follows_kappa_s);
  std::printf("eta follows kappa: mean error 10 s after the step eta %.4f, kappa %.4f\n", e.eta,
              e.kappa);
  EXPECT_LT(e.kappa, 0.1);
  EXPECT_LT(e.eta, e.kappa + 0.01);
}

TEST(NmheLetsAnUnexcitedEtaFollowKappa, NotWhenTheRuleIsOff) {
  const SettledErrors held = settled_errors(0.0);
  std::printf("eta held: mean error 10 s after the step eta %.4f, kappa %.4f\n", held.eta,
              held.kappa);
  EXPECT_GT(held.eta, 0.25);  // The old ground's 1 against 0.7.
}

}  // namespace
}  // namespace furrow::nmhe
