// `furrow run` on the default configuration: completes, keeps the vehicle on the figure-8,
// and writes a log and a summary that agree with each other (docs/outputs.md).

#include <gtest/gtest.h>
#include <signal.h>

#include <cmath>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "process.hpp"

namespace furrow::testing {
namespace {

constexpr const char* kDefaultConfig = "configs/ekf_pure_pursuit.toml";

struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::size_t column(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) return i;
    }
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
  double number(std::size_t row, const std::string& name) const {
    const std::size_t index = column(name);
    if (index >= rows[row].size()) {
      ADD_FAILURE() << "row " << row << " has " << rows[row].size() << " cells, header has "
                    << header.size();
      return std::nan("");
    }
    const std::string& cell = rows[row][index];
    return cell.empty() ? std::nan("") : std::stod(cell);
  }
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::stringstream stream(line);
  while (std::getline(stream, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

/// Reads complete lines only: a trailing line without '\n' is what a killed writer may leave.
CsvTable read_csv(const std::string& path, bool* last_line_complete = nullptr) {
  const std::string text = read_file(path);
  CsvTable table;
  std::size_t begin = 0;
  bool first = true;
  while (begin < text.size()) {
    const std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) {
      if (last_line_complete) *last_line_complete = false;
      return table;
    }
    const std::string line = text.substr(begin, end - begin);
    if (first) {
      table.header = split(line);
      first = false;
    } else {
      table.rows.push_back(split(line));
    }
    begin = end + 1;
  }
  if (last_line_complete) *last_line_complete = true;
  return table;
}

struct SegmentMeans {
  double straight_mean = 0, curve_mean = 0, max = 0;
};

SegmentMeans recompute(const CsvTable& log, const std::string& truth_x, const std::string& truth_y,
                       const std::string& ref_x, const std::string& ref_y) {
  double straight_sum = 0, curve_sum = 0;
  int straight_count = 0, curve_count = 0;
  SegmentMeans means;
  const std::size_t segment = log.column("segment");
  for (std::size_t row = 0; row < log.rows.size(); ++row) {
    const double error = std::hypot(log.number(row, truth_x) - log.number(row, ref_x),
                                    log.number(row, truth_y) - log.number(row, ref_y));
    if (log.rows[row][segment] == "straight") {
      straight_sum += error;
      ++straight_count;
    } else {
      EXPECT_EQ(log.rows[row][segment], "curve");
      curve_sum += error;
      ++curve_count;
    }
    means.max = std::max(means.max, error);
  }
  means.straight_mean = straight_sum / straight_count;
  means.curve_mean = curve_sum / curve_count;
  return means;
}

class DefaultRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    directory_ = new std::string(temporary_directory("default_run"));
    result_ = new ProcessResult(run_furrow({"run", kDefaultConfig, "--out", *directory_}));
  }
  static void TearDownTestSuite() {
    delete directory_;
    delete result_;
  }
  static std::string* directory_;
  static ProcessResult* result_;
};
std::string* DefaultRun::directory_ = nullptr;
ProcessResult* DefaultRun::result_ = nullptr;

TEST_F(DefaultRun, CompletesWithExitCodeZeroAndPrintsTheResultTable) {
  ASSERT_EQ(result_->exit_code, 0) << result_->err;
  EXPECT_NE(result_->out.find("Euclidean error [cm]"), std::string::npos) << result_->out;
  EXPECT_NE(result_->out.find("tractor"), std::string::npos);
  EXPECT_NE(result_->out.find("Execution time [us]"), std::string::npos);
}

TEST_F(DefaultRun, SummaryTrackingErrorsEqualErrorsRecomputedFromTheLog) {
  ASSERT_EQ(result_->exit_code, 0) << result_->err;
  const CsvTable log = read_csv(*directory_ + "/log.csv");
  const std::string summary = read_file(*directory_ + "/summary.json");
  ASSERT_FALSE(log.rows.empty());
  EXPECT_EQ(json_number(summary, {"ticks"}), static_cast<double>(log.rows.size()));

  const SegmentMeans tractor = recompute(log, "true_xt", "true_yt", "ref_xt", "ref_yt");
  const SegmentMeans trailer = recompute(log, "true_xi", "true_yi", "ref_xi", "ref_yi");
  // summary.json prints 9 significant digits.
  const double tolerance = 1e-7;
  EXPECT_NEAR(json_number(summary, {"tracking", "tractor", "straight_mean_m"}),
              tractor.straight_mean, tolerance);
  EXPECT_NEAR(json_number(summary, {"tracking", "tractor", "curve_mean_m"}), tractor.curve_mean,
              tolerance);
  EXPECT_NEAR(json_number(summary, {"tracking", "tractor", "max_m"}), tractor.max, tolerance);
  EXPECT_NEAR(json_number(summary, {"tracking", "trailer", "straight_mean_m"}),
              trailer.straight_mean, tolerance);
  EXPECT_NEAR(json_number(summary, {"tracking", "trailer", "curve_mean_m"}), trailer.curve_mean,
              tolerance);
  EXPECT_NEAR(json_number(summary, {"tracking", "trailer", "max_m"}), trailer.max, tolerance);
}

TEST_F(DefaultRun, VehicleStaysOnTheFigureEight) {
  ASSERT_EQ(result_->exit_code, 0) << result_->err;
  const CsvTable log = read_csv(*directory_ + "/log.csv");
  const std::string summary = read_file(*directory_ + "/summary.json");
  EXPECT_EQ(json_number(summary, {"faults"}), 0.0);
  EXPECT_EQ(json_number(summary, {"fallbacks"}), 0.0);

  // The vehicle starts at rest while the time-based reference leaves at v_ref = 1 m/s; the
  // wheel speed answers with tau = 2.05 s, so the start-up lag stays below v_ref * tau.
  // After 10 s (about 5 tau) that transient has decayed and "on track" means within 1 m.
  const double v_ref_mps = 1.0;
  const double tau_s = 2.05;
  double startup_max_m = 0.0;
  double tracking_max_m = 0.0;
  for (std::size_t row = 0; row < log.rows.size(); ++row) {
    const double error =
        std::max(log.number(row, "err_tractor_m"), log.number(row, "err_trailer_m"));
    (log.number(row, "t") < 10.0 ? startup_max_m : tracking_max_m) =
        std::max(log.number(row, "t") < 10.0 ? startup_max_m : tracking_max_m, error);
  }
  EXPECT_LT(startup_max_m, v_ref_mps * tau_s);
  EXPECT_LT(tracking_max_m, 1.0);

  // The baseline controller and the EKF ignore the wet patches' slip, so they may trail the
  // paper's frameworks (0.17-0.37 m means in the field) but must stay within half a metre.
  const SegmentMeans tractor = recompute(log, "true_xt", "true_yt", "ref_xt", "ref_yt");
  const SegmentMeans trailer = recompute(log, "true_xi", "true_yi", "ref_xi", "ref_yi");
  EXPECT_LT(tractor.straight_mean, 0.5);
  EXPECT_LT(tractor.curve_mean, 0.5);
  EXPECT_LT(trailer.straight_mean, 0.5);
  EXPECT_LT(trailer.curve_mean, 0.5);
}

TEST_F(DefaultRun, LogHasTheDocumentedColumnsAndNoNonFiniteCommand) {
  ASSERT_EQ(result_->exit_code, 0) << result_->err;
  const CsvTable log = read_csv(*directory_ + "/log.csv");
  for (const char* name : {"t",
                           "segment",
                           "ref_xt",
                           "ref_yt",
                           "ref_psit",
                           "ref_xi",
                           "ref_yi",
                           "ref_psii",
                           "ref_v",
                           "meas_xt",
                           "meas_yt",
                           "meas_xi",
                           "meas_yi",
                           "meas_v",
                           "meas_delta_t",
                           "meas_delta_i",
                           "meas_hp",
                           "meas_beta",
                           "est_xt",
                           "est_yt",
                           "est_psit",
                           "est_xi",
                           "est_yi",
                           "est_psii",
                           "est_v",
                           "est_mu",
                           "est_kappa",
                           "est_eta",
                           "est_beta",
                           "cmd_delta_t",
                           "cmd_delta_i",
                           "cmd_hp",
                           "est_prepare_us",
                           "est_feedback_us",
                           "ctl_prepare_us",
                           "ctl_feedback_us",
                           "true_xt",
                           "true_yt",
                           "true_psit",
                           "true_xi",
                           "true_yi",
                           "true_psii",
                           "true_v",
                           "true_mu",
                           "true_kappa",
                           "true_eta",
                           "true_beta"}) {
    log.column(name);
  }
  for (std::size_t row = 0; row < log.rows.size(); ++row) {
    ASSERT_EQ(log.rows[row].size(), log.header.size()) << "row " << row;
    for (const char* name : {"cmd_delta_t", "cmd_delta_i", "cmd_hp"}) {
      ASSERT_TRUE(std::isfinite(log.number(row, name))) << name << " at row " << row;
    }
  }
}

TEST(FurrowRun, SetOverridesTheConfigFromTheCommandLine) {
  const std::string directory = temporary_directory("set_override");
  const ProcessResult result = run_furrow(
      {"run", kDefaultConfig, "--out", directory, "--quiet", "--set", "run.duration_s=4"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const CsvTable log = read_csv(directory + "/log.csv");
  // Ticks at 0, 0.2, ..., 4.0 s.
  EXPECT_EQ(log.rows.size(), 21u);
  EXPECT_NE(read_file(directory + "/config.toml").find("duration_s = 4"), std::string::npos);
}

/// Every cell except the measured times (columns ending in _us), which depend on the machine.
std::vector<std::vector<std::string>> deterministic_cells(const CsvTable& log) {
  std::vector<std::vector<std::string>> cells;
  for (const auto& row : log.rows) {
    std::vector<std::string> kept;
    for (std::size_t i = 0; i < row.size() && i < log.header.size(); ++i) {
      const std::string& name = log.header[i];
      if (name.size() < 3 || name.compare(name.size() - 3, 3, "_us") != 0) kept.push_back(row[i]);
    }
    cells.push_back(std::move(kept));
  }
  return cells;
}

TEST(FurrowRun, SameSeedGivesAnIdenticalLogAndAnotherSeedDoesNot) {
  const std::string first = temporary_directory("seed_first");
  const std::string second = temporary_directory("seed_second");
  const std::string other = temporary_directory("seed_other");
  const std::vector<std::string> common = {"--quiet", "--set", "run.duration_s=20"};
  auto run_into = [&](const std::string& directory, const std::string& seed) {
    std::vector<std::string> arguments = {"run", kDefaultConfig, "--out", directory};
    arguments.insert(arguments.end(), common.begin(), common.end());
    arguments.push_back("--set");
    arguments.push_back("run.seed=" + seed);
    const ProcessResult result = run_furrow(arguments);
    EXPECT_EQ(result.exit_code, 0) << result.err;
    return read_csv(directory + "/log.csv");
  };
  const CsvTable a = run_into(first, "11");
  const CsvTable b = run_into(second, "11");
  const CsvTable c = run_into(other, "12");
  ASSERT_EQ(a.rows.size(), 101u);
  EXPECT_EQ(a.header, b.header);
  EXPECT_EQ(deterministic_cells(a), deterministic_cells(b));
  EXPECT_NE(deterministic_cells(a), deterministic_cells(c));
}

TEST(FurrowRun, SigintInRealtimeModeStopsCleanlyWithExitCode7AndIntactOutputs) {
  const std::string directory = temporary_directory("sigint");
  const ProcessResult result = run_furrow_and_signal(
      {"run", kDefaultConfig, "--out", directory, "--set", "run.mode=\"realtime\""}, 1.5, SIGINT);
  EXPECT_EQ(result.exit_code, 7) << result.err;
  bool complete = false;
  const CsvTable log = read_csv(directory + "/log.csv", &complete);
  EXPECT_TRUE(complete);
  // 1.5 s at 5 Hz: about 8 ticks; scheduling noise allows a few either way.
  EXPECT_GE(log.rows.size(), 4u);
  EXPECT_LE(log.rows.size(), 12u);
  const std::string summary = read_file(directory + "/summary.json");
  EXPECT_NE(summary.find("\"outcome\": \"interrupted\""), std::string::npos) << summary;
  EXPECT_EQ(json_number(summary, {"ticks"}), static_cast<double>(log.rows.size()));
  EXPECT_TRUE(std::isfinite(json_number(summary, {"timing_us", "jitter", "mean"})));
  // The last row is the stop itself: the safe stop (hydrostat 0) written to the hardware,
  // whose write succeeded; every earlier row ran the controller.
  ASSERT_FALSE(log.rows.empty());
  const std::size_t last = log.rows.size() - 1;
  EXPECT_EQ(log.number(last, "cmd_mode"), 1.0);
  EXPECT_EQ(log.number(last, "cmd_hp"), 0.0);
  EXPECT_EQ(log.number(last, "hw_result"), 0.0);
  for (std::size_t row = 0; row < last; ++row) EXPECT_EQ(log.number(row, "cmd_mode"), 0.0) << row;
  EXPECT_NE(summary.find("\"message\": \"interrupted by signal: safe stop sent\""),
            std::string::npos)
      << summary;
  EXPECT_NE(summary.find("\"safe_stop\": {\"sent\": true, \"result\": 0"), std::string::npos)
      << summary;
}

TEST(FurrowRun, LogKilledMidRunStillParsesRowByRow) {
  const std::string directory = temporary_directory("sigkill");
  run_furrow_and_signal(
      {"run", kDefaultConfig, "--out", directory, "--set", "run.mode=\"realtime\""}, 1.2, SIGKILL);
  const CsvTable log = read_csv(directory + "/log.csv");
  ASSERT_GE(log.rows.size(), 3u);
  for (const auto& row : log.rows) ASSERT_EQ(row.size(), log.header.size());
}

}  // namespace
}  // namespace furrow::testing
