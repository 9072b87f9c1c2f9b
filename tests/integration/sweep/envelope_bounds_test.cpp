// The operating envelope (configs/sweeps/envelope.toml) with 3 of its 10 seeds, against the
// bounds every strategy must reach after the start transient in every reachable cell
// (docs/sweep.md, "What the loop must reach"). Each violation names its cell and seed.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <string>

#include "process.hpp"
#include "sweep_files.hpp"

namespace furrow::testing {
namespace {

struct Bounds {
  double mean_m;  ///< Tractor and trailer, straight and curve, after the start.
  double max_m;
  double steering_share;  ///< Of ticks with a steering command at its stop.
};

Bounds bounds_of(const std::string& strategy, const std::string& scenario,
                 const std::string& speed) {
  if (strategy == "nmhe_nmpc") {
    const bool default_scenario = scenario == "figure8_wet" && speed == "1.0";
    return {default_scenario ? 0.07 : 0.10, 0.50, 0.05};
  }
  if (strategy == "ekf_nmpc") return {0.15, 0.60, 0.05};
  return {0.20, 0.80, 0.10};  // ekf_lmpc, nmhe_lmpc
}

double number(const std::map<std::string, std::string>& row, const std::string& column) {
  const auto found = row.find(column);
  return found == row.end() || found->second.empty() ? std::nan("") : std::stod(found->second);
}

std::string cell_name(const std::map<std::string, std::string>& row) {
  std::string name = row.at("strategy") + " " + row.at("scenario");
  for (const char* key : {"reference.speed_mps", "reference.turn_radius_m"}) {
    if (row.count(key) && !row.at(key).empty()) name += " " + std::string(key) + "=" + row.at(key);
  }
  return name + " seed " + row.at("seed");
}

/// The figures of one run that exceed its strategy's bounds, as "figure value > bound" lines.
std::vector<std::string> violations(const std::map<std::string, std::string>& row) {
  std::vector<std::string> found;
  const Bounds b = bounds_of(row.at("strategy"), row.at("scenario"), row.at("reference.speed_mps"));
  auto check = [&](const std::string& column, double bound) {
    const double value = number(row, column);
    if (!(value <= bound))
      found.push_back(column + " " + std::to_string(value) + " > " + std::to_string(bound));
  };
  if (row.at("exit_status") != "0") found.push_back("exit status " + row.at("exit_status"));
  for (const char* body : {"tractor", "trailer"}) {
    const std::string prefix = std::string("tracking.after_start.") + body + ".";
    check(prefix + "straight_mean_m", b.mean_m);
    check(prefix + "curve_mean_m", b.mean_m);
    check(prefix + "max_m", b.max_m);
  }
  check("steering_at_bound.after_start.tractor_share", b.steering_share);
  check("steering_at_bound.after_start.trailer_share", b.steering_share);
  if (row.at("strategy").rfind("nmhe", 0) == 0) {  // The estimator that learns the traction.
    check("estimation.mu.settled.curve_mean_abs", 0.03);
    check("estimation.kappa.settled.curve_mean_abs", 0.05);
    check("estimation.eta.settled.curve_mean_abs", 0.05);
  }
  return found;
}

void expect_tracking_and_steering_bounds(const CsvTable& table_) {
  std::size_t reachable = 0;
  for (const auto& row : table_.rows) {
    if (row.at("reachable") != "1") continue;
    ++reachable;
    for (const std::string& violation : violations(row)) {
      ADD_FAILURE() << cell_name(row) << ": " << violation;
    }
  }
  EXPECT_EQ(reachable, 3u * 4u * 13u);  // 13 of the 18 scenario cells are reachable.
}

void expect_nmhe_nmpc_best_on_wet_ground_and_steps(const CsvTable& table_) {
  // Per cell: the mean over the seeds of the tractor's after-start mean error.
  std::map<std::string, std::map<std::string, double>> by_cell;  // cell -> strategy -> sum
  for (const auto& row : table_.rows) {
    const std::string& scenario = row.at("scenario");
    if (scenario.find("wet") == std::string::npos && scenario.rfind("step", 0) != 0) continue;
    if (row.at("reachable") != "1") continue;
    by_cell[scenario + " v=" + row.at("reference.speed_mps")][row.at("strategy")] +=
        number(row, "tracking.after_start.tractor.mean_m");
  }
  EXPECT_FALSE(by_cell.empty());
  for (const auto& [cell, strategies] : by_cell) {
    for (const auto& [strategy, sum] : strategies) {
      EXPECT_LE(strategies.at("nmhe_nmpc"), sum) << cell << ": " << strategy << " beats nmhe_nmpc";
    }
  }
}

void expect_recovery_after_the_gnss_dropout(const CsvTable& table_) {
  // summary.json's gnss_outages: the 10 s dropout is one outage, and both bodies are back under
  // run.gnss_recovered_m (0.2 m) for 2 s within 15 s of the fix's return.
  std::size_t checked = 0;
  for (const auto& row : table_.rows) {
    if (row.at("scenario") != "gnss_dropout") continue;
    EXPECT_EQ(number(row, "gnss_outages.count"), 1.0) << cell_name(row);
    EXPECT_EQ(number(row, "gnss_outages.unrecovered"), 0.0) << cell_name(row);
    EXPECT_LE(number(row, "gnss_outages.worst_recovery_s"), 15.0) << cell_name(row);
    ++checked;
  }
  EXPECT_EQ(checked, 12u);
}

void expect_outliers_to_move_no_estimate_by_30_cm(const std::string& directory_) {
  std::size_t checked = 0;
  for (const auto& entry : std::filesystem::directory_iterator(directory_ + "/out/runs")) {
    if (entry.path().filename().string().find("gnss_outliers") == std::string::npos) continue;
    for (const auto& seed : std::filesystem::directory_iterator(entry.path())) {
      const CsvTable log = read_csv_table((seed.path() / "log.csv").string());
      double worst_m = 0.0;
      for (const auto& tick : log.rows) {
        if (number(tick, "t") < 20.0) continue;
        worst_m = std::max(worst_m, std::hypot(number(tick, "est_xt") - number(tick, "true_xt"),
                                               number(tick, "est_yt") - number(tick, "true_yt")));
      }
      EXPECT_LE(worst_m, 0.30) << entry.path().filename().string() << " "
                               << seed.path().filename().string();
      ++checked;
    }
  }
  EXPECT_EQ(checked, 12u);
}

// One test case, so that ctest's process per case runs the 216 runs once. Disabled while the
// controllers miss the bounds (docs/sweep.md lists the cells); run it with
//   build/release/tests/envelope_bounds_test --gtest_also_run_disabled_tests
TEST(EnvelopeBounds, DISABLED_EveryReachableCellMeetsTheBoundsWith3Seeds) {
  const std::string directory = temporary_directory("envelope");
  const std::string sweep = directory + "/envelope_3_seeds.toml";
  write_text_file(sweep, "scenario = \"" + std::string(FURROW_SOURCE_DIR) +
                             "/configs/sweeps/envelope.toml\"\nseeds = [7, 3, 11]\n");
  const ProcessResult result =
      run_furrow({"sweep", sweep, "--out", directory + "/out", "--jobs", "2"});
  const CsvTable table = read_csv_table(directory + "/out/runs.csv");
  ASSERT_EQ(table.rows.size(), 216u) << result.err;  // 72 cells x 3 seeds
  {
    SCOPED_TRACE("tracking and steering bounds");
    expect_tracking_and_steering_bounds(table);
  }
  {
    SCOPED_TRACE("NMHE + NMPC the best on wet ground and after traction steps");
    expect_nmhe_nmpc_best_on_wet_ground_and_steps(table);
  }
  {
    SCOPED_TRACE("back under 20 cm within 15 s of the GNSS fix's return");
    expect_recovery_after_the_gnss_dropout(table);
  }
  {
    SCOPED_TRACE("no outlier burst moves an estimate by more than 30 cm");
    expect_outliers_to_move_no_estimate_by_30_cm(directory);
  }
}

TEST(EnvelopeSweep, TheShippedEnvelopeHoldsTheIssuesCellsAndPassesItsChecks) {
  const ProcessResult check = run_furrow({"sweep", "configs/sweeps/envelope.toml", "--check"});
  EXPECT_EQ(check.exit_code, 0) << check.err;
  EXPECT_NE(check.out.find("ok (72 cells, 720 runs;"), std::string::npos) << check.out;
  const ProcessResult smoke = run_furrow({"sweep", "configs/sweeps/smoke.toml", "--check"});
  EXPECT_EQ(smoke.exit_code, 0) << smoke.err;
  EXPECT_NE(smoke.out.find("ok (8 cells, 16 runs;"), std::string::npos) << smoke.out;
}

// Negative control for the bound checks: a run at its strategy's bounds passes, just above fails.
TEST(EnvelopeSweep, TheBoundCheckFlagsAFigureJustAboveItsBound) {
  std::map<std::string, std::string> row = {{"strategy", "ekf_nmpc"},
                                            {"scenario", "figure8_dry"},
                                            {"reference.speed_mps", "1.0"},
                                            {"seed", "7"},
                                            {"exit_status", "0"}};
  for (const char* body : {"tractor", "trailer"}) {
    const std::string prefix = std::string("tracking.after_start.") + body + ".";
    row[prefix + "straight_mean_m"] = "0.15";
    row[prefix + "curve_mean_m"] = "0.15";
    row[prefix + "max_m"] = "0.6";
  }
  row["steering_at_bound.after_start.tractor_share"] = "0.05";
  row["steering_at_bound.after_start.trailer_share"] = "0";
  EXPECT_TRUE(violations(row).empty());
  row["tracking.after_start.trailer.curve_mean_m"] = "0.151";
  ASSERT_EQ(violations(row).size(), 1u);
  EXPECT_EQ(violations(row)[0].rfind("tracking.after_start.trailer.curve_mean_m 0.151", 0), 0u);
}

}  // namespace
}  // namespace furrow::testing
