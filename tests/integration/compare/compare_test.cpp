// `furrow compare`: configs run per seed, or run directories read, give the paper's tables
// whose figures equal each run's summary.json (p99 times: log.csv's, nearest rank).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "results_test_support.hpp"

namespace furrow::testing {
namespace {

/// The number at `keys` inside the run labelled `label` in compare.json.
double compared(const std::string& json, const std::string& label, std::vector<std::string> keys) {
  keys.insert(keys.begin(), label);  // The label is the first value of each run's object.
  return json_number(json, keys);
}

double nearest_rank_p99(std::vector<double> values) {
  values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return std::isnan(v); }),
               values.end());
  std::sort(values.begin(), values.end());
  const auto rank = static_cast<std::size_t>(std::ceil(0.99 * static_cast<double>(values.size())));
  return values[std::max<std::size_t>(rank, 1) - 1];
}

TEST(FurrowCompare, ConfigsPerSeedGiveFiniteFiguresEqualToEachRunsSummary) {
  const std::string out = temporary_directory("compare-configs");
  const ProcessResult result =
      run_furrow({"compare", "configs/ekf_pure_pursuit.toml", "configs/ekf_nmpc.toml", "--seeds",
                  "7,3", "--set", "run.duration_s=24", "--out", out});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_TRUE(contains(result.out, "| paper (field): NMHE + NMPC |  |  | 16.65 | 33.09 |"))
      << result.out;
  const std::string json = read_file(out + "/compare.json");
  EXPECT_EQ(read_file(out + "/compare.md").substr(0, 40), result.out.substr(0, 40));
  for (const std::string label :
       {"ekf_pure_pursuit_seed7", "ekf_pure_pursuit_seed3", "ekf_nmpc_seed7", "ekf_nmpc_seed3"}) {
    const std::string run = out + "/runs/" + label;
    const std::string summary = read_file(run + "/summary.json");
    for (const std::string body : {"tractor", "trailer"}) {
      for (const std::string key : {"straight_mean_m", "curve_mean_m", "mean_m", "max_m"}) {
        const double value = compared(json, label, {"tracking", body, key});
        EXPECT_TRUE(std::isfinite(value)) << label << " " << body << " " << key;
        EXPECT_EQ(value, json_number(summary, {"tracking", body, key})) << label << " " << key;
      }
    }
    for (const std::string phase : {"est_feedback", "ctl_feedback", "est_prepare"}) {
      const std::string role = phase.rfind("est", 0) == 0 ? "estimator" : "controller";
      const std::string step = phase.substr(4) + "_us";
      EXPECT_EQ(compared(json, label, {"timing", role, step, "mean"}),
                json_number(summary, {"timing_us", phase, "mean"}))
          << label << " " << phase;
      const auto log = read_log_columns(run + "/log.csv");
      EXPECT_EQ(compared(json, label, {"timing", role, step, "p99"}),
                nearest_rank_p99(numbers(log.at(phase + "_us"))))
          << label << " " << phase;
    }
    for (const std::string key : {"fallbacks", "deadline_misses"}) {
      EXPECT_EQ(compared(json, label, {"counts", key}), json_number(summary, {key})) << key;
    }
    for (const std::string body : {"tractor", "trailer"}) {
      EXPECT_EQ(compared(json, label, {"after_start", body, "curve_mean_m"}),
                json_number(summary, {"tracking", "after_start", body, "curve_mean_m"}));
      EXPECT_EQ(compared(json, label, {"steering_at_bound_share", body}),
                json_number(summary, {"steering_at_bound", body + "_share"}));
    }
    for (const std::string parameter : {"mu", "kappa", "eta"}) {
      const double error = compared(json, label, {"estimation_error", parameter});
      EXPECT_TRUE(std::isfinite(error) && error >= 0.0 && error < 0.5) << error;
      EXPECT_EQ(error, json_number(summary, {"estimation", parameter, "mean_abs"}));
    }
    EXPECT_LT(compared(json, label, {"estimation_error", "tractor_position_m"}), 0.1);
  }
  EXPECT_TRUE(std::isfinite(
      compared(json, "ekf_nmpc_seed7", {"timing", "controller", "qp_iterations_mean"})));
}

TEST(FurrowCompare, RunDirectoriesAreReadAsTheyAreAndAMissingSummaryIsNamed) {
  const std::string root = temporary_directory("compare-runs");
  record_run("ekf_pure_pursuit", 24.0, root + "/a");
  const ProcessResult ok = run_furrow({"compare", "--runs", root + "/a", "--out", root + "/cmp"});
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_EQ(compared(read_file(root + "/cmp/compare.json"), "a", {"tracking", "tractor", "mean_m"}),
            json_number(read_file(root + "/a/summary.json"), {"tracking", "tractor", "mean_m"}));

  std::filesystem::remove(root + "/a/summary.json");
  const ProcessResult missing =
      run_furrow({"compare", "--runs", root + "/a", "--out", root + "/cmp"});
  EXPECT_EQ(missing.exit_code, 11) << missing.err;
  EXPECT_TRUE(contains(missing.err, "furrow compare: " + root +
                                        "/a/summary.json: missing (every run directory has one)"))
      << missing.err;
}

TEST(FurrowCompare, BadCommandLinesAreUsageErrors) {
  EXPECT_EQ(run_furrow({"compare", "configs/ekf_pure_pursuit.toml"}).exit_code, 2);
  const ProcessResult seeds = run_furrow(
      {"compare", "configs/ekf_pure_pursuit.toml", "--seeds", "7,x", "--out", "/tmp/unused"});
  EXPECT_EQ(seeds.exit_code, 2);
  EXPECT_TRUE(contains(seeds.err, "--seeds: expected comma-separated non-negative integers"))
      << seeds.err;
}

}  // namespace
}  // namespace furrow::testing
