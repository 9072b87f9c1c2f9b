#pragma once
// The cells and runs of a sweep: scenarios x their axes x the sweep's axes x strategies, each
// cell run once per seed, in a fixed order; the deterministic 1/N of them a shard runs; and the
// checks made before anything runs (every cell's configuration, its reachability).

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "sweep_spec.hpp"

namespace furrow::runtime {

struct SweepCell {
  std::size_t index = 0;
  std::string strategy;  ///< The strategy's name.
  std::filesystem::path config;
  std::string scenario;
  /// One label per SweepPlan::key_columns ("" where this cell does not vary the key).
  std::vector<std::string> key_values;
  std::vector<SweepOverride> overrides;  ///< In order: the sweep's, the scenario's, the axes'.
  bool reachable = true;                 ///< Set by check_sweep_cells.
};

struct SweepRun {
  std::size_t index = 0;  ///< Position in the whole sweep (the row order of runs.csv).
  std::size_t cell = 0;
  std::uint64_t seed = 0;
};

struct SweepPlan {
  std::vector<std::string> key_columns;  ///< Every varied key, in first-use order.
  std::vector<SweepCell> cells;
  std::vector<SweepRun> runs;     ///< Cell by cell, seeds in the file's order.
  std::uint64_t fingerprint = 0;  ///< Of every run's configuration, to match shards up.
};

SweepPlan plan_sweep(const SweepSpec& spec);

/// The runs of shard `shard` of `shards` (1-based): every run whose index is shard - 1 modulo
/// shards, so consecutive runs (one cell's seeds) spread over the shards.
std::vector<SweepRun> shard_runs(const SweepPlan& plan, std::size_t shard, std::size_t shards);

/// A reference speed at most this share of the traction-limited top speed is reachable.
inline constexpr double kReachableSpeedShare = 0.9;

struct SweepCheck {
  std::vector<std::string> errors;  ///< One line each, `--set` sites mapped into the sweep file.
  int exit_code = 0;                ///< kExitConfig or kExitPluginLoad when errors.
};

/// Assembles every cell as `furrow run` would (without running) and sets each cell's
/// `reachable`: its fastest reference speed <= 90 % of mu_min x K x 100 %, mu_min the lowest
/// longitudinal traction the simulated ground has (1 on other hardware).
SweepCheck check_sweep_cells(SweepPlan& plan);

}  // namespace furrow::runtime
