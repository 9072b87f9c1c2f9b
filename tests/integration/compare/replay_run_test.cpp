// `furrow run` with hardware "replay": a recorded sim run replayed through the same EKF gives
// the logged estimates bit for bit, through the NMHE estimates near the truth; a missing log is
// refused by check and run, a truncated one names its line.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "results_test_support.hpp"

namespace furrow::testing {
namespace {

constexpr double kRecordedDuration_s = 30.0;

/// Replays `recording`/log.csv with configs/replay/<config>.toml into `out`.
ProcessResult replay(const std::string& config, const std::string& recording,
                     const std::string& out, const std::vector<std::string>& overrides = {}) {
  const std::string log = recording + "/log.csv";
  std::vector<std::string> arguments = {
      "run",    "configs/replay/" + config + ".toml",
      "--set",  "hardware.log_path=\"" + log + "\"",
      "--set",  "controller.log_path=\"" + log + "\"",
      "--set",  "run.duration_s=" + std::to_string(kRecordedDuration_s),
      "--out",  out,
      "--quiet"};
  for (const auto& item : overrides) arguments.insert(arguments.end(), {"--set", item});
  return run_furrow(arguments);
}

/// Rows on which any estimate column's text differs between the two logs.
int rows_with_other_estimates(const std::string& recorded_log, const std::string& replayed_log) {
  const auto recorded = read_log_columns(recorded_log);
  const auto replayed = read_log_columns(replayed_log);
  int differing = 0;
  const std::size_t rows = recorded.at("t").size();
  EXPECT_EQ(replayed.at("t").size(), rows);
  for (std::size_t row = 0; row < rows && row < replayed.at("t").size(); ++row) {
    bool differs = false;
    for (const auto& [name, fields] : recorded) {
      const bool estimate = name.rfind("est_", 0) == 0 && name.find("_us") == std::string::npos;
      if (estimate && replayed.count(name)) differs |= fields[row] != replayed.at(name)[row];
    }
    differing += differs ? 1 : 0;
  }
  return differing;
}

TEST(ReplayRun, SameEkfOnARecordedSimRunReproducesTheLoggedEstimatesBitForBit) {
  const std::string root = temporary_directory("replay-ekf");
  record_run("ekf_pure_pursuit", kRecordedDuration_s, root + "/recorded");
  const ProcessResult result = replay("ekf", root + "/recorded", root + "/replayed");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  // log.csv writes each double in its shortest round-trip form, so equal text is equal bits.
  EXPECT_EQ(rows_with_other_estimates(root + "/recorded/log.csv", root + "/replayed/log.csv"), 0);
  const auto replayed = read_log_columns(root + "/replayed/log.csv");
  const auto recorded = read_log_columns(root + "/recorded/log.csv");
  EXPECT_EQ(replayed.at("err_tractor_m"), recorded.at("err_tractor_m"));  // Truth replayed too.
  EXPECT_EQ(replayed.at("cmd_hp"), recorded.at("cmd_hp"));

  // Negative control: a 3 % different GNSS noise setting changes the estimates.
  const ProcessResult other =
      replay("ekf", root + "/recorded", root + "/other", {"estimator.noise.gnss_position_m=0.031"});
  ASSERT_EQ(other.exit_code, 0) << other.err;
  EXPECT_GT(rows_with_other_estimates(root + "/recorded/log.csv", root + "/other/log.csv"), 100);
}

TEST(ReplayRun, NmheOnARecordedSimRunEstimatesWithinStatedDistancesOfTheTruth) {
  const std::string root = temporary_directory("replay-nmhe");
  record_run("ekf_pure_pursuit", kRecordedDuration_s, root + "/recorded");
  const ProcessResult result = replay("nmhe", root + "/recorded", root + "/replayed");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  auto log = read_log_columns(root + "/replayed/log.csv");
  const auto t = numbers(log.at("t"));
  const auto x = numbers(log.at("est_xt")), y = numbers(log.at("est_yt"));
  const auto true_x = numbers(log.at("true_xt")), true_y = numbers(log.at("true_yt"));
  const auto mu = numbers(log.at("est_mu")), true_mu = numbers(log.at("true_mu"));
  double position_sum_m = 0.0, position_max_m = 0.0, mu_sum = 0.0;
  int mu_samples = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double error_m = std::hypot(x[i] - true_x[i], y[i] - true_y[i]);
    position_sum_m += error_m;
    position_max_m = std::max(position_max_m, error_m);
    if (t[i] >= 10.0) {  // After the NMHE's window has filled and its traction settled.
      mu_sum += std::abs(mu[i] - true_mu[i]);
      ++mu_samples;
    }
  }
  // Measured on seed 7: 1.9 cm mean, 7.0 cm max.
  EXPECT_LT(position_sum_m / static_cast<double>(t.size()), 0.04);
  EXPECT_LT(position_max_m, 0.15);
  EXPECT_LT(mu_sum / mu_samples, 0.1);
}

TEST(ReplayRun, CheckAndRunRefuseAMissingLogNamingTheKey) {
  for (const std::string command : {"check", "run"}) {
    const ProcessResult result = run_furrow({command, "configs/replay/ekf.toml", "--set",
                                             "hardware.log_path=\"no/such/log.csv\"", "--set",
                                             "controller.log_path=\"no/such/log.csv\""});
    EXPECT_EQ(result.exit_code, 3) << command << "\n" << result.err;
    EXPECT_TRUE(contains(result.err, "<command line>:1:1: hardware.log_path: file '"))
        << result.err;
    EXPECT_TRUE(contains(result.err, "no/such/log.csv' does not exist")) << result.err;
  }
}

TEST(ReplayRun, TruncatedLogIsRefusedWithItsLineNumber) {
  const std::string root = temporary_directory("replay-truncated");
  record_run("ekf_pure_pursuit", 4.0, root + "/recorded");
  const std::string text = read_file(root + "/recorded/log.csv");
  std::filesystem::create_directories(root + "/cut");
  // 21 rows + header; cut the last row in half, as a run killed mid-write would not but a
  // copy that ran out of space would.
  std::ofstream(root + "/cut/log.csv") << text.substr(0, text.size() - 300);
  const ProcessResult result = replay("ekf", root + "/cut", root + "/replayed");
  EXPECT_EQ(result.exit_code, 3) << result.err;  // The replay plugins' validate reads the log.
  EXPECT_TRUE(contains(result.err, "hardware.log_path: " + root +
                                       "/cut/log.csv:22: last line has no newline: the log is "
                                       "truncated"))
      << result.err;
}

}  // namespace
}  // namespace furrow::testing
