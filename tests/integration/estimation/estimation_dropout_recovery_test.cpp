// `furrow run configs/nmhe_nmpc.toml` and `configs/ekf_nmpc.toml` on one lap of the figure-8 on
// dry ground (seed 3) with a 10 s GNSS dropout at 30 s (on the first curve): both estimators
// dead-reckon through it and the loop is back under 20 cm within 15 s of the fix's return.
// Negative control: the paper's NMHE (constant forgetting, no hold of what the window learnt,
// no gate) loses its position through the same dropout.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "process.hpp"

namespace furrow::testing {
namespace {

constexpr double kFixReturnsS = 40.0;

struct Recovery {
  double worst_estimate_error_m = 0.0;   ///< Tractor position estimate vs truth, 25-55 s.
  double back_under_20cm_after_s = 0.0;  ///< Last tick >= 20 cm (tractor or trailer) after the fix.
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream stream(line);
  for (std::string cell; std::getline(stream, cell, ',');) cells.push_back(cell);
  return cells;
}

Recovery recovery_of(const std::string& config, const std::vector<std::string>& settings,
                     const std::string& label) {
  const std::string directory = temporary_directory(config + "_dropout_" + label);
  std::vector<std::string> arguments = {"run", "configs/" + config + ".toml", "--out", directory,
                                        "--quiet"};
  const std::vector<std::string> scenario = {
      "run.seed=3", "reference.laps=1", "hardware.traction.mode=constant",
      "hardware.traction.patches=[]", "hardware.gnss.dropouts=[{start_s=30.0,duration_s=10.0}]"};
  for (const auto& list : {scenario, settings}) {
    for (const auto& setting : list) {
      arguments.push_back("--set");
      arguments.push_back(setting);
    }
  }
  const ProcessResult result = run_furrow(arguments);
  EXPECT_EQ(result.exit_code, 0) << result.err;
  std::stringstream log(read_file(directory + "/log.csv"));
  std::string line;
  std::getline(log, line);
  const std::vector<std::string> header = split(line);
  const auto column = [&](const char* name) {
    const auto found = std::find(header.begin(), header.end(), name);
    EXPECT_NE(found, header.end()) << name;
    return static_cast<std::size_t>(found - header.begin());
  };
  const std::size_t t = column("t"), tractor = column("err_tractor_m"),
                    trailer = column("err_trailer_m"), ex = column("est_xt"), ey = column("est_yt"),
                    tx = column("true_xt"), ty = column("true_yt");
  Recovery recovery;
  while (std::getline(log, line)) {
    const std::vector<std::string> cells = split(line);
    const double time_s = std::stod(cells[t]);
    if (time_s >= 25.0 && time_s <= 55.0) {
      recovery.worst_estimate_error_m = std::max(
          recovery.worst_estimate_error_m, std::hypot(std::stod(cells[ex]) - std::stod(cells[tx]),
                                                      std::stod(cells[ey]) - std::stod(cells[ty])));
    }
    const double error_m = std::max(std::stod(cells[tractor]), std::stod(cells[trailer]));
    if (time_s >= kFixReturnsS && time_s <= kFixReturnsS + 30.0 && error_m >= 0.2) {
      recovery.back_under_20cm_after_s = time_s - kFixReturnsS + 0.2;
    }
  }
  std::printf("%s: worst estimate error %.3f m, back under 20 cm %.1f s after the fix\n",
              config.c_str(), recovery.worst_estimate_error_m, recovery.back_under_20cm_after_s);
  return recovery;
}

TEST(EstimationDropoutRecovery, NmheNmpcIsBackOnTrackWithinFifteenSeconds) {
  const Recovery r = recovery_of("nmhe_nmpc", {}, "defaults");
  // Measured (seed 3): worst estimate error 0.64 m, back under 20 cm 2.6 s after the fix.
  EXPECT_LT(r.worst_estimate_error_m, 1.0);
  EXPECT_LT(r.back_under_20cm_after_s, 15.0);
}

TEST(EstimationDropoutRecovery, EkfNmpcIsBackOnTrackWithinFifteenSeconds) {
  const Recovery r = recovery_of("ekf_nmpc", {}, "defaults");
  // Measured (seed 3): worst estimate error 0.37 m, back under 20 cm 10.8 s after the fix.
  EXPECT_LT(r.worst_estimate_error_m, 0.6);
  EXPECT_LT(r.back_under_20cm_after_s, 15.0);
}

TEST(EstimationDropoutRecovery, ThePapersConstantForgettingLosesThePosition) {
  const Recovery r =
      recovery_of("nmhe_nmpc",
                  {"estimator.arrival.hold_unexcited=false",
                   "estimator.arrival.d_update=[10,10,0.1,10,10,0.1,0.25,0.25,0.25,1,1]",
                   "estimator.gating.enabled=false"},
                  "paper");
  // Measured (seed 3): 2.27 m. Once the last fix leaves the window nothing holds the positions.
  EXPECT_GT(r.worst_estimate_error_m, 1.5);
}

}  // namespace
}  // namespace furrow::testing
