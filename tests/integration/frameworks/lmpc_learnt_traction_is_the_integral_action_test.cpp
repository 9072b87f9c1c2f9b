// configs/ekf_lmpc.toml and nmhe_lmpc.toml plan with the estimator's learnt traction and no
// drift observer (drift_gain = 0): the estimator's mu, kappa, eta are the loop's integral action
// on what the ground does. On the default scenario (the wet figure-8 at 1 m/s, seed 6) EKF +
// LMPC stays within 45 cm after the start; negative control: the drift observer of the
// full-traction model (drift_gain = 0.05, the plugin's default) added on top is a second
// integrator on the same error, and at the wet patches' edges the two overshoot together.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "process.hpp"

namespace furrow::testing {
namespace {

/// The worst tractor or trailer error after the start transient (summary.json's after_start).
double after_start_max_m(const std::string& name, const std::vector<std::string>& settings) {
  const std::string directory = temporary_directory(name);
  std::vector<std::string> arguments = {
      "run", "configs/ekf_lmpc.toml", "--out", directory, "--set", "run.seed=6"};
  for (const std::string& setting : settings) {
    arguments.push_back("--set");
    arguments.push_back(setting);
  }
  const ProcessResult result = run_furrow(arguments);
  EXPECT_EQ(result.exit_code, 0) << result.err;
  if (result.exit_code != 0) return 1e9;
  const std::string summary = read_file(directory + "/summary.json");
  return std::max(json_number(summary, {"tracking", "after_start", "tractor", "max_m"}),
                  json_number(summary, {"tracking", "after_start", "trailer", "max_m"}));
}

TEST(LmpcLearntTractionIsTheIntegralAction, EkfLmpcStaysWithinHalfAMetreOnTheDefaultScenario) {
  const double max_m = after_start_max_m("lmpc_one_integrator", {});
  std::printf("ekf_lmpc, seed 6: after-start max %.3f m\n", max_m);
  EXPECT_LT(max_m, 0.5);  // Measured 0.451 m.
}

TEST(LmpcLearntTractionIsTheIntegralAction, NotWithTheDriftObserverOnTop) {
  const double max_m = after_start_max_m("lmpc_two_integrators", {"controller.drift_gain=0.05"});
  std::printf("ekf_lmpc + drift observer, seed 6: after-start max %.3f m\n", max_m);
  EXPECT_GT(max_m, 0.65);  // Measured 0.752 m.
}

}  // namespace
}  // namespace furrow::testing
