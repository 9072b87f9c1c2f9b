// The sweep's plan: cells as the cartesian product of scenarios, their axes, the file's axes and
// the strategies, in a fixed order; shards that partition the runs; the fingerprint that tells
// shards of different sweeps apart.
#include "sweep_plan.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>

namespace furrow::runtime {
namespace {

class SweepPlanTest : public ::testing::Test {
 protected:
  void SetUp() override {
    directory_ = std::filesystem::temp_directory_path() /
                 ("furrow_sweep_plan_" + std::to_string(::getpid()));
    std::filesystem::create_directories(directory_);
    for (const char* name : {"a.toml", "b.toml"}) std::ofstream(directory_ / name) << "\n";
  }
  void TearDown() override { std::filesystem::remove_all(directory_); }

  SweepSpec load(const std::string& text, const char* name = "sweep.toml") {
    std::ofstream(directory_ / name) << text;
    SweepSpecResult result = load_sweep_spec(directory_ / name);
    for (const auto& error : result.errors) ADD_FAILURE() << error.to_string();
    return result.spec.value_or(SweepSpec{});
  }

  std::filesystem::path directory_;
};

constexpr const char* kSweep =
    "strategies = [\"a.toml\", \"b.toml\"]\nseeds = [5, 1, 9]\nset = [\"run.duration_s=5\"]\n"
    "[[scenarios]]\nname = \"s1\"\nvary = {\"reference.speed_mps\" = [1.0, 1.2]}\n"
    "[[scenarios]]\nname = \"s2\"\nset = [\"reference.laps=1\"]\n"
    "[vary]\nreference.curve_radius_m = [6.0, 10.0]\n";

TEST_F(SweepPlanTest, CellsAreScenariosByTheirValuesInOdometerOrderWithStrategiesSideBySide) {
  const SweepPlan plan = plan_sweep(load(kSweep));
  ASSERT_EQ(plan.cells.size(), (2u * 2u + 2u) * 2u);
  EXPECT_EQ(plan.key_columns,
            (std::vector<std::string>{"reference.speed_mps", "reference.curve_radius_m"}));
  const SweepCell& second = plan.cells[1];
  EXPECT_EQ(second.strategy, "b");
  EXPECT_EQ(second.scenario, "s1");
  EXPECT_EQ(second.key_values, (std::vector<std::string>{"1.0", "6.0"}));
  EXPECT_EQ(plan.cells[2].key_values,
            (std::vector<std::string>{"1.0", "10.0"}));  // Last turns fastest.
  EXPECT_EQ(plan.cells[4].key_values, (std::vector<std::string>{"1.2", "6.0"}));
  const SweepCell& last = plan.cells.back();
  EXPECT_EQ(last.scenario, "s2");
  EXPECT_EQ(last.key_values, (std::vector<std::string>{"", "10.0"}));
  std::vector<std::string> overrides;
  for (const auto& o : last.overrides) overrides.push_back(o.text);
  EXPECT_EQ(overrides, (std::vector<std::string>{"run.duration_s=5", "reference.laps=1",
                                                 "reference.curve_radius_m=10.0"}));
  ASSERT_EQ(plan.runs.size(), plan.cells.size() * 3);
  EXPECT_EQ(plan.runs[4].cell, 1u);
  EXPECT_EQ(plan.runs[4].seed, 1u);  // Seeds in the file's order.
}

TEST_F(SweepPlanTest, ShardsPartitionTheRunsRoundRobin) {
  const SweepPlan plan = plan_sweep(load(kSweep));
  for (std::size_t shards = 1; shards <= 5; ++shards) {
    std::multiset<std::size_t> seen;
    for (std::size_t shard = 1; shard <= shards; ++shard) {
      for (const SweepRun& run : shard_runs(plan, shard, shards)) {
        EXPECT_EQ(run.index % shards, shard - 1);
        seen.insert(run.index);
      }
    }
    EXPECT_EQ(seen.size(), plan.runs.size());
    EXPECT_EQ(std::set<std::size_t>(seen.begin(), seen.end()).size(), plan.runs.size());
  }
}

TEST_F(SweepPlanTest, TheFingerprintFollowsEveryRunsConfiguration) {
  const std::uint64_t base = plan_sweep(load(kSweep)).fingerprint;
  EXPECT_EQ(plan_sweep(load(kSweep)).fingerprint, base);
  std::string other = kSweep;
  other.replace(other.find("run.duration_s=5"), 16, "run.duration_s=6");
  EXPECT_NE(plan_sweep(load(other)).fingerprint, base);
}

TEST_F(SweepPlanTest, ASweepFileCanStartFromAnotherAndReplaceItsSeeds) {
  load(kSweep);
  const SweepSpec spec = load("scenario = \"sweep.toml\"\nseeds = [7]\n", "one_seed.toml");
  EXPECT_EQ(spec.seeds, (std::vector<std::uint64_t>{7}));
  ASSERT_EQ(spec.strategies.size(), 2u);
  EXPECT_EQ(spec.strategies[0].config, (directory_ / "a.toml").lexically_normal());
  EXPECT_EQ(plan_sweep(spec).runs.size(), 12u);
}

}  // namespace
}  // namespace furrow::runtime
