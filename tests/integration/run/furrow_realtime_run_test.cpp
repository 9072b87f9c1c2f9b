// `furrow run` and the real-time machinery end to end: parallel preparations give the serial
// run's log, a sensor feed that goes quiet ends the run with a safe stop and exit code 8, and
// a realtime priority that cannot be had is warned about once without stopping the run.

#include <gtest/gtest.h>
#include <signal.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "process.hpp"

namespace furrow::testing {
namespace {

using Rows = std::vector<std::vector<std::string>>;

/// Header and rows of a log, cell by cell.
Rows read_rows(const std::string& path) {
  Rows rows;
  std::stringstream text(read_file(path));
  std::string line;
  while (std::getline(text, line)) {
    std::vector<std::string> cells;
    std::string cell;
    std::stringstream stream(line);
    while (std::getline(stream, cell, ',')) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    rows.push_back(std::move(cells));
  }
  return rows;
}

std::string cell(const Rows& rows, std::size_t row, const std::string& column) {
  for (std::size_t i = 0; i < rows.front().size(); ++i) {
    if (rows.front()[i] == column) return i < rows[row].size() ? rows[row][i] : "<short row>";
  }
  ADD_FAILURE() << "no column " << column;
  return {};
}

/// Every cell except the measured times (columns ending in _us).
Rows without_timings(const Rows& rows) {
  Rows kept;
  const std::vector<std::string>& header = rows.front();
  for (const auto& row : rows) {
    std::vector<std::string> cells;
    for (std::size_t i = 0; i < row.size() && i < header.size(); ++i) {
      const std::string& name = header[i];
      if (name.size() < 3 || name.compare(name.size() - 3, 3, "_us") != 0) cells.push_back(row[i]);
    }
    kept.push_back(std::move(cells));
  }
  return kept;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(FurrowRealtimeRun, ParallelPreparationsGiveTheSerialRunsLogExceptMeasuredTimes) {
  // NMHE and NMPC both prepare real work (sensitivities, condensing) for the next tick.
  const std::string serial = temporary_directory("prepare_serial");
  const std::string parallel = temporary_directory("prepare_parallel");
  const std::vector<std::string> common = {"--quiet", "--set", "run.duration_s=20"};
  auto run_into = [&](const std::string& directory, const std::string& parallel_prepare) {
    std::vector<std::string> arguments = {"run",   "configs/nmhe_nmpc.toml",
                                          "--out", directory,
                                          "--set", "run.parallel_prepare=" + parallel_prepare};
    arguments.insert(arguments.end(), common.begin(), common.end());
    const ProcessResult result = run_furrow(arguments);
    EXPECT_EQ(result.exit_code, 0) << result.err;
    return read_rows(directory + "/log.csv");
  };
  const Rows a = run_into(serial, "false");
  const Rows b = run_into(parallel, "true");
  ASSERT_EQ(a.size(), 102u);  // Header and ticks at 0, 0.2, ..., 20 s.
  ASSERT_EQ(b.front(), a.front());
  EXPECT_EQ(without_timings(b), without_timings(a));
  const std::string summary = read_file(parallel + "/summary.json");
  EXPECT_TRUE(contains(summary, "\"parallel_prepare\": true")) << summary;
  EXPECT_EQ(json_number(summary, {"prepare_failures", "estimator"}), 0.0);
  EXPECT_EQ(json_number(summary, {"prepare_failures", "controller"}), 0.0);
  EXPECT_TRUE(contains(read_file(serial + "/summary.json"), "\"parallel_prepare\": false"));
}

TEST(FurrowRealtimeRun, AQuietSensorFeedEndsTheRunWithASafeStopAndExitCode8) {
  const std::string directory = temporary_directory("sensor_timeout");
  const std::string config = temporary_directory("sensor_timeout_config") + "/stale.toml";
  {
    std::ofstream file(config);
    file << "[run]\nperiod_s = 0.2\nduration_s = 10.0\nsensor_timeout_s = 1.0\n"
         << "[plugins]\nsearch_paths = \"" << FURROW_RUN_FIXTURE_DIR << "\"\n"
         << "[estimator]\ntype = \"ekf\"\n"
         << "[controller]\ntype = \"pure_pursuit\"\n"
         << "[hardware]\ntype = \"fixture_stale_hardware\"\nfresh_for_s = 2.0\n";
  }
  const ProcessResult result = run_furrow({"run", config, "--out", directory, "--quiet"});
  ASSERT_EQ(result.exit_code, 8) << result.err;
  const std::string message =
      "no sensor data for 1.2 s (hardware 'fixture_stale_hardware': no fresh packet): "
      "safe stop sent";
  EXPECT_TRUE(contains(result.err, "furrow: run ended: " + message)) << result.err;

  // Fresh reads up to 1.8 s; at 3.0 s the data is 1.2 s old, past the 1 s timeout.
  const Rows log = read_rows(directory + "/log.csv");
  ASSERT_EQ(log.size(), 17u);
  EXPECT_EQ(cell(log, 16, "t"), "3");
  EXPECT_EQ(cell(log, 16, "cmd_mode"), "1");
  EXPECT_EQ(cell(log, 16, "cmd_hp"), "0");
  EXPECT_EQ(cell(log, 16, "hw_result"), "1");  // The read was degraded; the write went out.
  for (std::size_t row = 1; row < 16; ++row) EXPECT_EQ(cell(log, row, "cmd_mode"), "0") << row;

  const std::string summary = read_file(directory + "/summary.json");
  EXPECT_TRUE(contains(summary, "\"outcome\": \"sensor_timeout\"")) << summary;
  EXPECT_TRUE(contains(summary, "\"message\": \"" + message + "\"")) << summary;
  EXPECT_EQ(json_number(summary, {"exit_code"}), 8.0);
  EXPECT_EQ(json_number(summary, {"ticks"}), 16.0);
  EXPECT_EQ(json_number(summary, {"sensor", "stale_reads"}), 6.0);
  EXPECT_NEAR(json_number(summary, {"sensor", "longest_gap_s"}), 1.2, 1e-8);
  EXPECT_TRUE(contains(summary, "\"safe_stop\": {\"sent\": true, \"result\": 0")) << summary;
}

TEST(FurrowRealtimeRun, ARealtimePriorityThatCannotBeHadIsWarnedAboutOnceAndTheRunGoesOn) {
  const std::string directory = temporary_directory("realtime_priority");
  const ProcessResult result =
      run_furrow({"run", "configs/ekf_pure_pursuit.toml", "--out", directory, "--quiet", "--set",
                  "run.mode=realtime", "--set", "run.duration_s=1", "--set",
                  "run.realtime_priority=10", "--set", "run.parallel_prepare=true"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const std::string summary = read_file(directory + "/summary.json");
  EXPECT_EQ(json_number(summary, {"scheduling", "realtime_priority"}), 10.0);
  EXPECT_EQ(json_number(summary, {"ticks"}), 6.0);
  // Whether SCHED_FIFO is allowed depends on the machine; the warning comes exactly when not.
  const bool applied = contains(summary, "\"realtime_priority_applied\": true");
  const std::string warning = "furrow: warning: cannot run at SCHED_FIFO priority 10";
  std::size_t warnings = 0;
  for (std::size_t at = result.err.find(warning); at != std::string::npos;
       at = result.err.find(warning, at + 1)) {
    ++warnings;
  }
  EXPECT_EQ(warnings, applied ? 0u : 1u) << result.err;
}

TEST(FurrowRealtimeRun, SigtermWithThePreparationWorkerRunningEndsInASafeStopAndExitCode7) {
  // With the worker thread alive, SIGTERM still ends the run on the next tick with a safe stop.
  const std::string directory = temporary_directory("sigterm_parallel");
  const ProcessResult result =
      run_furrow_and_signal({"run", "configs/ekf_pure_pursuit.toml", "--out", directory, "--quiet",
                             "--set", "run.mode=realtime", "--set", "run.parallel_prepare=true"},
                            1.5, SIGTERM);
  ASSERT_EQ(result.exit_code, 7) << result.err;
  EXPECT_TRUE(contains(result.err, "furrow: run ended: interrupted by signal: safe stop sent"))
      << result.err;
  const Rows log = read_rows(directory + "/log.csv");
  // 1.5 s at 5 Hz: about 8 ticks and the stop; scheduling noise allows a few either way.
  ASSERT_GE(log.size(), 5u);
  ASSERT_LE(log.size(), 14u);
  const std::size_t last = log.size() - 1;
  EXPECT_EQ(cell(log, last, "cmd_mode"), "1");
  EXPECT_EQ(cell(log, last, "cmd_hp"), "0");
  EXPECT_EQ(cell(log, last, "hw_result"), "0");
  const std::string summary = read_file(directory + "/summary.json");
  EXPECT_TRUE(contains(summary, "\"outcome\": \"interrupted\"")) << summary;
  EXPECT_EQ(json_number(summary, {"ticks"}), static_cast<double>(last));
}

TEST(FurrowRealtimeRun, TheRealTimeSettingsAreCheckedLikeEveryOtherKey) {
  const ProcessResult result =
      run_furrow({"check", "configs/ekf_pure_pursuit.toml", "--set", "run.sensor_timeout_s=0",
                  "--set", "run.phase_deadline_action=abort", "--set", "run.realtime_priority=100",
                  "--set", "run.parallel_prepare=1"});
  EXPECT_EQ(result.exit_code, 3);
  EXPECT_EQ(result.err,
            "<command line>:1:22: run.sensor_timeout_s: value 0 is out of range [0.001, 3600]\n"
            "<command line>:2:27: run.phase_deadline_action: \"abort\" is not one of: "
            "\"fallback\", \"log\"\n"
            "<command line>:3:23: run.realtime_priority: value 100 is out of range [0, 99]\n"
            "<command line>:4:22: run.parallel_prepare: expected boolean, got integer\n"
            "configs/ekf_pure_pursuit.toml: 4 errors\n");
}

}  // namespace
}  // namespace furrow::testing
