#pragma once
// Runs a sweep's runs as child processes of `furrow run`, up to `jobs` at once: a run that
// crashes ends only itself (its exit status is recorded). A progress bar with an ETA is drawn
// on stderr when it is a terminal. A stop request (SIGINT/SIGTERM) launches nothing more,
// passes SIGTERM to the running children and waits for them.

#include <atomic>
#include <filesystem>
#include <vector>

#include "sweep_plan.hpp"
#include "sweep_table.hpp"

namespace furrow::runtime {

struct SweepRunnerOptions {
  std::filesystem::path furrow_binary;     ///< The `furrow` executable the children run.
  std::filesystem::path output_directory;  ///< Runs go to DIR/runs/<cell>/seed-<seed>/.
  std::size_t jobs = 1;
  bool progress = true;
};

/// The row of every run that was started, in run order.
std::vector<SweepRow> run_sweep(const SweepPlan& plan, const std::vector<SweepRun>& runs,
                                const SweepRunnerOptions& options,
                                const std::atomic<bool>& stop_requested);

/// DIR/runs/<cell>-<strategy>-<scenario>/seed-<seed>.
std::filesystem::path run_directory(const std::filesystem::path& output_directory,
                                    const SweepCell& cell, std::uint64_t seed);

}  // namespace furrow::runtime
