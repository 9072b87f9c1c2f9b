#pragma once
// Runs `furrow` on a config with injected faults and reads back its log and summary, and the
// safety check every fault test makes: no non-finite or out-of-range command was written,
// by the core's log (cmd_*) and by the simulated vehicle's own record (hw_rx_*,
// hw_bad_commands).

#include <string>
#include <vector>

#include "process.hpp"

namespace furrow::testing {

struct FaultRun {
  ProcessResult process;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::string summary;
  std::string output_directory;

  /// The column's cells as numbers (NaN for empty cells); a test failure if it is absent.
  std::vector<double> column(const std::string& name) const;
  /// The times `t` of the rows whose `name` cell is non-zero.
  std::vector<double> times_where(const std::string& name) const;
};

/// The default scenario (figure-8, sim, seed 7), fast, 20 s (ticks at 0, 0.2, ..., 20), with
/// the two plugins and the test plugins' directory on the search path. `estimator_keys` go
/// into the [estimator] table; `extra` is appended after the [controller] table's type, so it
/// may start with more controller keys.
std::string fault_config(const std::string& estimator, const std::string& controller,
                         const std::string& extra, const std::string& estimator_keys = "");

/// Writes `toml` to a fresh directory and runs `furrow run` on it with `options`, writing into
/// a new output directory beside it.
FaultRun run_fault_config(const std::string& name, const std::string& toml,
                          const std::vector<std::string>& options = {});

/// stderr and every file the run wrote, one after the other (for "is this message logged").
std::string everything_written(const FaultRun& run);

/// One message per row whose command (cmd_*) or whose received command (hw_rx_*) is
/// non-finite or outside the sim's default actuator ranges, whose hw_rx_* differs from its
/// cmd_*, or whose hw_bad_commands is not 0. Empty when every command was safe.
std::vector<std::string> unsafe_commands(const FaultRun& run);

/// The times 0, 0.2, ... of the ticks in [begin_s, end_s), as the log writes them.
std::vector<double> tick_times(double begin_s, double end_s, double period_s = 0.2);

}  // namespace furrow::testing
