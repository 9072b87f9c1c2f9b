// summary.md's "At a glance" table: a row per scenario cell, a column per strategy, the
// tractor's after-start mean (worst seed's max) in cm, the row's best in bold, and the runs
// that left the track.
#include "sweep_glance.hpp"

#include <gtest/gtest.h>

namespace furrow::runtime {
namespace {

SweepRow row(std::size_t cell, const std::string& strategy, const std::string& speed,
             std::uint64_t seed, double mean_m, double max_m, bool left) {
  SweepRow r;
  r.cell = cell;
  r.strategy = strategy;
  r.scenario = "figure8_dry";
  r.key_values = {speed};
  r.seed = seed;
  r.leaves = {{"tracking.after_start.tractor.mean_m", std::to_string(mean_m)},
              {"tracking.after_start.tractor.max_m", std::to_string(max_m)},
              {"left_track.left", left ? "1" : "0"}};
  return r;
}

TEST(SweepGlance, OneRowPerScenarioCellOneColumnPerStrategyTheBestInBold) {
  SweepTable table;
  table.key_columns = {"reference.speed_mps"};
  table.rows = {row(0, "nmhe_nmpc", "1.0", 7, 0.030, 0.20, false),
                row(0, "nmhe_nmpc", "1.0", 3, 0.050, 0.40, false),
                row(1, "ekf_lmpc", "1.0", 7, 0.060, 0.30, false),
                row(1, "ekf_lmpc", "1.0", 3, 0.080, 0.35, false),
                row(2, "nmhe_nmpc", "1.5", 7, 1.50, 4.0, true),
                row(2, "nmhe_nmpc", "1.5", 3, 0.50, 2.0, true),
                row(3, "ekf_lmpc", "1.5", 7, 0.10, 2.5, true),
                row(3, "ekf_lmpc", "1.5", 3, 0.20, 0.9, false)};
  const std::string md = glance_markdown(summarize_cells(table), table);
  EXPECT_NE(
      md.find("| scenario | keys | reachable | nmhe_nmpc | ekf_lmpc |\n|---|---|---|---|---|\n"),
      std::string::npos)
      << md;
  EXPECT_NE(md.find("| figure8_dry | reference.speed_mps=1.0 | yes | **4.0** (40) | 7.0 (35) |\n"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| figure8_dry | reference.speed_mps=1.5 | yes | 100.0 (400) left 2/2 | "
                    "**15.0** (250) left 1/2 |\n"),
            std::string::npos)
      << md;
}

}  // namespace
}  // namespace furrow::runtime
