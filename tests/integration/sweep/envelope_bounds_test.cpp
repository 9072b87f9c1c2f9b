// The operating envelope (configs/sweeps/envelope.toml) with 3 of its 10 seeds, against the
// bounds every strategy must reach after the start transient in every reachable cell
// (docs/sweep.md, "What the loop must reach"). The cells that miss a bound today are listed in
// envelope_known_misses.txt: a miss outside that ledger fails the test (a regression), and so
// does a ledger entry that is met now (the ledger must shrink with the misses).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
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

/// The cell of a row: strategy, scenario and the keys it varies (no seed).
std::string cell_of(const std::map<std::string, std::string>& row) {
  std::string name = row.at("strategy") + " " + row.at("scenario");
  for (const char* key : {"reference.speed_mps", "reference.turn_radius_m"}) {
    if (row.count(key) && !row.at(key).empty()) name += " " + std::string(key) + "=" + row.at(key);
  }
  return name;
}

/// One bound missed: the cell, which bound (a word of the ledger), and the seed and figure.
struct Miss {
  std::string cell;
  std::string bound;  ///< exit, mean, max, steering, mu, kappa, eta, best, recovery, outliers.
  std::string detail;
};

/// The figures of one run that exceed its strategy's bounds.
std::vector<Miss> violations(const std::map<std::string, std::string>& row) {
  std::vector<Miss> found;
  const Bounds b = bounds_of(row.at("strategy"), row.at("scenario"), row.at("reference.speed_mps"));
  auto check = [&](const char* bound, const std::string& column, double limit) {
    const double value = number(row, column);
    if (!(value <= limit)) {
      found.push_back({cell_of(row), bound,
                       "seed " + row.at("seed") + ": " + column + " " + std::to_string(value) +
                           " > " + std::to_string(limit)});
    }
  };
  if (row.at("exit_status") != "0") {
    found.push_back({cell_of(row), "exit",
                     "seed " + row.at("seed") + ": exit status " + row.at("exit_status")});
  }
  for (const char* body : {"tractor", "trailer"}) {
    const std::string prefix = std::string("tracking.after_start.") + body + ".";
    check("mean", prefix + "straight_mean_m", b.mean_m);
    check("mean", prefix + "curve_mean_m", b.mean_m);
    check("max", prefix + "max_m", b.max_m);
  }
  check("steering", "steering_at_bound.after_start.tractor_share", b.steering_share);
  check("steering", "steering_at_bound.after_start.trailer_share", b.steering_share);
  // Both shipped estimators learn the traction (the EKF's traction = "estimated").
  check("mu", "estimation.mu.settled.curve_mean_abs", 0.03);
  check("kappa", "estimation.kappa.settled.curve_mean_abs", 0.05);
  check("eta", "estimation.eta.settled.curve_mean_abs", 0.05);
  return found;
}

void add_tracking_and_steering_misses(const CsvTable& table, std::vector<Miss>& misses) {
  std::size_t reachable = 0;
  for (const auto& row : table.rows) {
    if (row.at("reachable") != "1") continue;
    ++reachable;
    for (Miss& miss : violations(row)) misses.push_back(std::move(miss));
  }
  EXPECT_EQ(reachable, 3u * 4u * 13u);  // 13 of the 18 scenario cells are reachable.
}

void add_cells_where_nmhe_nmpc_is_not_the_best(const CsvTable& table, std::vector<Miss>& misses) {
  // Per cell with wet ground or a traction step: the mean over the seeds of the tractor's
  // after-start mean error, of each strategy.
  std::map<std::string, std::map<std::string, double>> by_cell;  // scenario -> strategy -> sum
  for (const auto& row : table.rows) {
    const std::string& scenario = row.at("scenario");
    if (scenario.find("wet") == std::string::npos && scenario.rfind("step", 0) != 0) continue;
    if (row.at("reachable") != "1") continue;
    std::map<std::string, std::string> cell = row;
    cell["strategy"] = "nmhe_nmpc";
    by_cell[cell_of(cell)][row.at("strategy")] +=
        number(row, "tracking.after_start.tractor.mean_m");
  }
  EXPECT_FALSE(by_cell.empty());
  for (const auto& [cell, strategies] : by_cell) {
    for (const auto& [strategy, sum] : strategies) {
      if (!(strategies.at("nmhe_nmpc") <= sum))
        misses.push_back({cell, "best", strategy + " better"});
    }
  }
}

void add_unrecovered_gnss_dropouts(const CsvTable& table, std::vector<Miss>& misses) {
  // summary.json's gnss_outages: the 10 s dropout is one outage, and both bodies are back under
  // run.gnss_recovered_m (0.2 m) for 2 s within 15 s of the fix's return.
  std::size_t checked = 0;
  for (const auto& row : table.rows) {
    if (row.at("scenario") != "gnss_dropout") continue;
    EXPECT_EQ(number(row, "gnss_outages.count"), 1.0) << cell_of(row);
    if (!(number(row, "gnss_outages.unrecovered") == 0.0 &&
          number(row, "gnss_outages.worst_recovery_s") <= 15.0)) {
      misses.push_back({cell_of(row), "recovery", "seed " + row.at("seed")});
    }
    ++checked;
  }
  EXPECT_EQ(checked, 12u);
}

void add_outlier_moves_over_30_cm(const std::string& directory, std::vector<Miss>& misses) {
  std::size_t checked = 0;
  for (const auto& entry : std::filesystem::directory_iterator(directory + "/out/runs")) {
    if (entry.path().filename().string().find("gnss_outliers") == std::string::npos) continue;
    for (const auto& seed : std::filesystem::directory_iterator(entry.path())) {
      const CsvTable log = read_csv_table((seed.path() / "log.csv").string());
      double worst_m = 0.0;
      for (const auto& tick : log.rows) {
        if (number(tick, "t") < 20.0) continue;
        worst_m = std::max(worst_m, std::hypot(number(tick, "est_xt") - number(tick, "true_xt"),
                                               number(tick, "est_yt") - number(tick, "true_yt")));
      }
      if (!(worst_m <= 0.30)) {
        misses.push_back({entry.path().filename().string(), "outliers",
                          seed.path().filename().string() + ": " + std::to_string(worst_m)});
      }
      ++checked;
    }
  }
  EXPECT_EQ(checked, 12u);
}

/// The ledger of known misses (envelope_known_misses.txt): "cell: bound" per line, # comments.
std::set<std::string> known_misses() {
  std::set<std::string> ledger;
  std::istringstream lines(read_text_file(std::string(FURROW_SOURCE_DIR) +
                                          "/tests/integration/sweep/envelope_known_misses.txt"));
  for (std::string line; std::getline(lines, line);) {
    if (line.empty() || line[0] == '#') continue;
    ledger.insert(line);
  }
  return ledger;
}

/// What differs between the misses and the ledger: every miss not in the ledger is a regression;
/// every ledger entry that no longer misses is met now and must leave the ledger, so the ledger
/// is always exactly what misses.
std::vector<std::string> ledger_differences(const std::vector<Miss>& misses,
                                            const std::set<std::string>& ledger) {
  std::vector<std::string> differences;
  std::set<std::string> missed;
  for (const Miss& miss : misses) {
    const std::string entry = miss.cell + ": " + miss.bound;
    missed.insert(entry);
    if (!ledger.count(entry)) {
      differences.push_back("new miss (a regression): " + entry + " (" + miss.detail + ")");
    }
  }
  for (const std::string& entry : ledger) {
    if (!missed.count(entry)) {
      differences.push_back("met now, remove it from envelope_known_misses.txt: " + entry);
    }
  }
  return differences;
}

// One test case, so that ctest's process per case runs the 216 runs once.
TEST(EnvelopeBounds, EveryReachableCellMeetsTheBoundsOrIsInTheLedgerOfKnownMisses) {
  const std::string directory = temporary_directory("envelope");
  const std::string sweep = directory + "/envelope_3_seeds.toml";
  write_text_file(sweep, "scenario = \"" + std::string(FURROW_SOURCE_DIR) +
                             "/configs/sweeps/envelope.toml\"\nseeds = [7, 3, 11]\n");
  const ProcessResult result =
      run_furrow({"sweep", sweep, "--out", directory + "/out", "--jobs", "2"});
  const CsvTable table = read_csv_table(directory + "/out/runs.csv");
  ASSERT_EQ(table.rows.size(), 216u) << result.err;  // 72 cells x 3 seeds
  std::vector<Miss> misses;
  add_tracking_and_steering_misses(table, misses);
  add_cells_where_nmhe_nmpc_is_not_the_best(table, misses);
  add_unrecovered_gnss_dropouts(table, misses);
  add_outlier_moves_over_30_cm(directory, misses);
  for (const std::string& difference : ledger_differences(misses, known_misses())) {
    ADD_FAILURE() << difference;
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
  for (const char* parameter : {"mu", "kappa", "eta"}) {
    row[std::string("estimation.") + parameter + ".settled.curve_mean_abs"] = "0.01";
  }
  EXPECT_TRUE(violations(row).empty());
  row["tracking.after_start.trailer.curve_mean_m"] = "0.151";
  ASSERT_EQ(violations(row).size(), 1u);
  EXPECT_EQ(violations(row)[0].cell, "ekf_nmpc figure8_dry reference.speed_mps=1.0");
  EXPECT_EQ(violations(row)[0].bound, "mean");
  EXPECT_EQ(
      violations(row)[0].detail.rfind("seed 7: tracking.after_start.trailer.curve_mean_m 0.151", 0),
      0u);
}

// Negative controls for the ledger: a miss outside it and a ledger entry that is met both fail.
TEST(EnvelopeSweep, TheLedgerFlagsANewMissAndAnEntryThatIsMetNow) {
  const std::vector<Miss> misses = {{"ekf_nmpc step_mu05", "max", "seed 3: 0.7 > 0.6"}};
  EXPECT_TRUE(ledger_differences(misses, {"ekf_nmpc step_mu05: max"}).empty());
  EXPECT_EQ(ledger_differences(misses, {}),
            std::vector<std::string>{
                "new miss (a regression): ekf_nmpc step_mu05: max (seed 3: 0.7 > 0.6)"});
  EXPECT_EQ(ledger_differences({}, {"ekf_nmpc step_mu05: max"}),
            std::vector<std::string>{
                "met now, remove it from envelope_known_misses.txt: ekf_nmpc step_mu05: max"});
  // The shipped ledger parses: entries only, no comment or blank line.
  for (const std::string& entry : known_misses()) {
    EXPECT_NE(entry.find(": "), std::string::npos) << entry;
  }
}

}  // namespace
}  // namespace furrow::testing
