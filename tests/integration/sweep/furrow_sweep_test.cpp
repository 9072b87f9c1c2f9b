// `furrow sweep` end to end: cells and runs.csv, per-cell summaries, shards whose merge equals
// the whole sweep row for row, a crashing run, reachability, and refused sweep files.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "process.hpp"
#include "sweep_files.hpp"

namespace furrow::testing {
namespace {

const std::string kConfigs = std::string(FURROW_SOURCE_DIR) + "/configs/";

/// 2 strategies x (wet at 1.0 and 1.2 m/s, dry at 1.0 m/s) x 2 seeds, 30 s runs: 12 runs.
std::string tiny_sweep(const std::string& directory) {
  const std::string path = directory + "/tiny.toml";
  write_text_file(path, "strategies = [\"" + kConfigs + "ekf_pure_pursuit.toml\", \"" + kConfigs +
                            "ekf_nmpc.toml\"]\n"
                            "seeds = [7, 3]\n"
                            "set = [\"run.duration_s=30\"]\n"
                            "[[scenarios]]\n"
                            "name = \"wet\"\n"
                            "vary = {\"reference.speed_mps\" = [1.0, 1.2]}\n"
                            "[[scenarios]]\n"
                            "name = \"dry\"\n"
                            "set = [\"hardware.traction.mode=constant\", "
                            "\"hardware.traction.patches=[]\"]\n");
  return path;
}

class FurrowSweep : public ::testing::Test {
 protected:
  void SetUp() override { directory_ = temporary_directory("sweep"); }
  std::string directory_;
};

TEST_F(FurrowSweep, RunsCsvHoldsOneRowPerRunWithItsCellSeedStatusAndSummaryFigures) {
  const std::string sweep = tiny_sweep(directory_);
  const ProcessResult result =
      run_furrow({"sweep", sweep, "--out", directory_ + "/whole", "--jobs", "2"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.out.find("12 runs"), std::string::npos) << result.out;
  const CsvTable table = read_csv_table(directory_ + "/whole/runs.csv");
  ASSERT_EQ(table.rows.size(), 12u);
  const std::vector<std::string> leading = {
      "run",  "cell",        "strategy", "scenario", "reference.speed_mps",
      "seed", "exit_status", "reachable"};
  ASSERT_GE(table.header.size(), leading.size());
  EXPECT_EQ(std::vector<std::string>(table.header.begin(), table.header.begin() + 8), leading);
  // Cells: scenario by scenario, the varied values in order, strategies side by side.
  EXPECT_EQ(table.rows[0].at("strategy"), "ekf_pure_pursuit");
  EXPECT_EQ(table.rows[2].at("strategy"), "ekf_nmpc");
  EXPECT_EQ(table.rows[1].at("seed"), "3");
  EXPECT_EQ(table.rows[4].at("reference.speed_mps"), "1.2");
  EXPECT_EQ(table.rows[8].at("scenario"), "dry");
  EXPECT_EQ(table.rows[8].at("reference.speed_mps"), "");
  // Every numeric leaf of the run's own summary.json, by dotted path.
  const std::string summary =
      read_file(directory_ + "/whole/runs/0001-ekf_nmpc-wet/seed-3/summary.json");
  const auto& row = table.rows[3];
  EXPECT_EQ(row.at("cell"), "1");
  EXPECT_DOUBLE_EQ(std::stod(row.at("tracking.after_start.tractor.curve_mean_m")),
                   json_number(summary, {"after_start", "tractor", "curve_mean_m"}));
  EXPECT_DOUBLE_EQ(std::stod(row.at("steering_at_bound.after_start.tractor_share")),
                   json_number(summary, {"steering_at_bound", "after_start", "tractor_share"}));
  EXPECT_EQ(row.at("left_track.left"), "0");
  EXPECT_EQ(row.at("estimation.kappa.samples"), "151");
  EXPECT_EQ(row.at("exit_status"), "0");
}

TEST_F(FurrowSweep, TheWholeSweepEqualsTheMergeOfItsShardsRowForRow) {
  const std::string sweep = tiny_sweep(directory_);
  ASSERT_EQ(run_furrow({"sweep", sweep, "--out", directory_ + "/whole"}).exit_code, 0);
  std::vector<std::string> merge = {"sweep", "merge"};
  std::size_t rows = 0;
  for (const char* shard : {"1/3", "2/3", "3/3"}) {
    const std::string out = directory_ + "/shard" + std::string(1, shard[0]);
    ASSERT_EQ(run_furrow({"sweep", sweep, "--out", out, "--shard", shard}).exit_code, 0);
    rows += read_csv_table(out + "/runs.csv").rows.size();
    merge.push_back(out);
  }
  EXPECT_EQ(rows, 12u);  // Each run in exactly one shard.
  merge.insert(merge.end(), {"--out", directory_ + "/merged"});
  const ProcessResult merged = run_furrow(merge);
  ASSERT_EQ(merged.exit_code, 0) << merged.err;
  EXPECT_EQ(first_difference(read_csv_table(directory_ + "/whole/runs.csv"),
                             read_csv_table(directory_ + "/merged/runs.csv")),
            "");
  EXPECT_EQ(read_file(directory_ + "/whole/summary.md"),
            read_file(directory_ + "/merged/summary.md"));
  // Negative control: a shard left out is noticed, and rows differ.
  const ProcessResult partial =
      run_furrow({"sweep", "merge", merge[2], merge[3], "--out", directory_ + "/partial"});
  EXPECT_EQ(partial.exit_code, 2);
  EXPECT_NE(partial.err.find("4 of 12 runs"), std::string::npos) << partial.err;
  CsvTable shifted = read_csv_table(directory_ + "/merged/runs.csv");
  shifted.rows[5]["tracking.tractor.max_m"] = "9";
  EXPECT_NE(first_difference(read_csv_table(directory_ + "/whole/runs.csv"), shifted), "");
}

TEST_F(FurrowSweep, CellsReportMeanStdWorstSeedFailuresAndReachability) {
  const std::string sweep = tiny_sweep(directory_);
  ASSERT_EQ(run_furrow({"sweep", sweep, "--out", directory_ + "/whole"}).exit_code, 0);
  const std::string summary = read_file(directory_ + "/whole/summary.json");
  const CsvTable table = read_csv_table(directory_ + "/whole/runs.csv");
  // Cell 0: ekf_pure_pursuit, wet, 1.0 m/s, seeds 7 and 3.
  const double a = std::stod(table.rows[0].at("tracking.after_start.tractor.curve_mean_m"));
  const double b = std::stod(table.rows[1].at("tracking.after_start.tractor.curve_mean_m"));
  const std::vector<std::string> figure = {"cells", "tracking.after_start.tractor.curve_mean_m"};
  EXPECT_NEAR(json_number(summary, {figure[0], figure[1], "mean"}), (a + b) / 2, 1e-8);
  EXPECT_NEAR(json_number(summary, {figure[0], figure[1], "std"}), std::abs(a - b) / std::sqrt(2.0),
              1e-8);
  EXPECT_EQ(json_number(summary, {figure[0], figure[1], "worst_seed"}), a > b ? 7 : 3);
  // Wet ground (mu 0.8): top speed 0.8 x 0.016 x 100 = 1.28 m/s, 90 % of it 1.152 m/s.
  EXPECT_NE(summary.find("\"cell\": 0, \"strategy\": \"ekf_pure_pursuit\", \"scenario\": \"wet\", "
                         "\"keys\": {\"reference.speed_mps\": \"1.0\"}, \"reachable\": true"),
            std::string::npos);
  EXPECT_NE(summary.find("\"cell\": 2, \"strategy\": \"ekf_pure_pursuit\", \"scenario\": \"wet\", "
                         "\"keys\": {\"reference.speed_mps\": \"1.2\"}, \"reachable\": false"),
            std::string::npos);
  EXPECT_NE(summary.find("\"runs\": 12,\n  \"failed\": 0,"), std::string::npos) << summary;
}

TEST_F(FurrowSweep, ACrashingRunIsRecordedAndTheOthersStillRun) {
  const std::string config = directory_ + "/crash.toml";
  write_text_file(config,
                  "[run]\nduration_s = 4.0\n[plugins]\nsearch_paths = \"" +
                      std::string(FURROW_SWEEP_FIXTURE_DIR) +
                      "\"\n[hardware]\ntype = \"fixture_crashing_hardware\"\n"
                      "[estimator]\ntype = \"ekf\"\n[controller]\ntype = \"pure_pursuit\"\n");
  const std::string sweep = directory_ + "/crash_sweep.toml";
  write_text_file(sweep,
                  "strategies = [\"crash.toml\"]\nseeds = [1, 2]\n"
                  "[vary]\n\"hardware.crash_at_s\" = [100.0, 1.0]\n");
  const ProcessResult result = run_furrow({"sweep", sweep, "--out", directory_ + "/out"});
  EXPECT_EQ(result.exit_code, 9) << result.err;  // Finished, some runs failed.
  const CsvTable table = read_csv_table(directory_ + "/out/runs.csv");
  ASSERT_EQ(table.rows.size(), 4u);
  EXPECT_EQ(table.rows[0].at("exit_status"), "0");
  EXPECT_EQ(table.rows[1].at("exit_status"), "0");
  EXPECT_EQ(table.rows[2].at("exit_status"), "134");  // 128 + SIGABRT
  EXPECT_EQ(table.rows[3].at("exit_status"), "134");
  EXPECT_EQ(table.rows[2].at("tracking.tractor.mean_m"), "");  // It left no summary.
  EXPECT_NE(read_file(directory_ + "/out/summary.json").find("\"failed\": 2"), std::string::npos);
}

TEST_F(FurrowSweep, ABadSweepFileIsRefusedWithFileLineColumnAndKey) {
  const std::string sweep = directory_ + "/bad.toml";
  write_text_file(sweep,
                  "strategies = [\"missing.toml\"]\n"
                  "seeds = [1, -2]\n"
                  "color = \"red\"\n"
                  "[[scenarios]]\n"
                  "set = [\"nokey\"]\n");
  const ProcessResult result = run_furrow({"sweep", sweep, "--out", directory_ + "/refused"});
  EXPECT_EQ(result.exit_code, 3);
  for (const std::string& expected :
       {sweep + ":1:15: strategies: cannot open strategy config file \"" + directory_ +
            "/missing.toml\"",
        sweep + ":2:13: seeds: value -2 is out of range [0, inf]",
        sweep +
            ":3:1: color: unknown key; expected one of: strategies, seeds, set, scenarios, vary",
        sweep + ":5:8: scenarios[0].set: malformed override \"nokey\"; expected dotted.key=value",
        sweep + ":4:1: scenarios[0].name: missing required key (string)"}) {
    EXPECT_NE(result.err.find(expected), std::string::npos) << expected << "\n" << result.err;
  }
  EXPECT_FALSE(std::filesystem::exists(directory_ + "/refused"));  // Nothing ran.
}

TEST_F(FurrowSweep, AnOverrideThatACellsConfigRefusesIsLocatedInTheSweepFile) {
  const std::string sweep = directory_ + "/cell.toml";
  write_text_file(sweep, "strategies = [\"" + kConfigs +
                             "ekf_nmpc.toml\"]\nseeds = [1]\n"
                             "[vary]\n\"run.period_s\" = [0.2, \"fast\"]\n");
  const ProcessResult result = run_furrow({"sweep", sweep, "--out", directory_ + "/out"});
  EXPECT_EQ(result.exit_code, 3);
  EXPECT_NE(result.err.find(sweep + ":4:24: run.period_s: expected real, got string (in "
                                    "'run.period_s=\"fast\"', strategy ekf_nmpc)"),
            std::string::npos)
      << result.err;
}

TEST_F(FurrowSweep, ShardAndJobsArgumentsAreChecked) {
  const std::string sweep = tiny_sweep(directory_);
  for (const std::vector<std::string>& arguments :
       std::vector<std::vector<std::string>>{{"--shard", "0/2"},
                                             {"--shard", "3/2"},
                                             {"--shard", "1"},
                                             {"--jobs", "0"},
                                             {"--frobnicate"}}) {
    std::vector<std::string> command = {"sweep", sweep, "--out", directory_ + "/out"};
    command.insert(command.end(), arguments.begin(), arguments.end());
    const ProcessResult result = run_furrow(command);
    EXPECT_EQ(result.exit_code, 2) << arguments.front() << "\n" << result.err;
  }
  const ProcessResult check = run_furrow({"sweep", sweep, "--check", "--shard", "2/5"});
  EXPECT_EQ(check.exit_code, 0) << check.err;
  EXPECT_NE(check.out.find("ok (6 cells, 12 runs; shard 2/5: 3 runs)"), std::string::npos)
      << check.out;
}

}  // namespace
}  // namespace furrow::testing
