// configs/nmhe_lmpc.toml and ekf_lmpc.toml plan with the estimator's learnt traction and no
// drift observer (drift_gain = 0): the estimator's mu, kappa, eta are the loop's integral action
// on what the ground does. A traction step to mu, kappa, eta 0.5 at 0.6 m/s (the envelope's
// step_mu05, seed 9) stays on track; negative control: the drift observer of the full-traction
// model (drift_gain = 0.05, the plugin's default) added on top is a second integrator on the
// same error, and the two lock into a weave between the steering stops that leaves the track.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "process.hpp"

namespace furrow::testing {
namespace {

/// The worst tractor error after the start transient (summary.json's after_start max).
double after_start_max_m(const std::string& config, const std::string& name,
                         const std::vector<std::string>& extra_settings) {
  const std::string directory = temporary_directory(name);
  std::vector<std::string> arguments = {
      "run",   "configs/" + config + ".toml",
      "--out", directory,
      "--set", "run.seed=9",
      "--set", "reference.speed_mps=0.6",
      "--set", "hardware.traction.mode=steps",
      "--set", "hardware.traction.patches=[]",
      "--set", "hardware.traction.steps=[{start_s = 60.0, mu = 0.5, kappa = 0.5, eta = 0.5}]"};
  for (const std::string& setting : extra_settings) {
    arguments.push_back("--set");
    arguments.push_back(setting);
  }
  const ProcessResult result = run_furrow(arguments);
  EXPECT_EQ(result.exit_code, 0) << result.err;
  if (result.exit_code != 0) return 1e9;
  const std::string summary = read_file(directory + "/summary.json");
  return json_number(summary, {"tracking", "after_start", "tractor", "max_m"});
}

TEST(LmpcLearntTractionIsTheIntegralAction, NmheLmpcStaysOnTrackAfterAStepToMuHalf) {
  const double max_m = after_start_max_m("nmhe_lmpc", "lmpc_one_integrator", {});
  std::printf("nmhe_lmpc, step to mu 0.5, seed 9: after-start max %.3f m\n", max_m);
  EXPECT_LT(max_m, 0.8);  // The envelope's LMPC bound; measured 0.603 m.
}

TEST(LmpcLearntTractionIsTheIntegralAction, NotWithTheDriftObserverOnTop) {
  const double max_m =
      after_start_max_m("nmhe_lmpc", "lmpc_two_integrators", {"controller.drift_gain=0.05"});
  std::printf("nmhe_lmpc + drift observer, step to mu 0.5, seed 9: after-start max %.3f m\n",
              max_m);
  EXPECT_GT(max_m, 1.0);  // Left the track: measured 1.43 m.
}

}  // namespace
}  // namespace furrow::testing
