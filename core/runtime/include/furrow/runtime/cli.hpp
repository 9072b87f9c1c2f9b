#pragma once
// The `furrow` command line: run, check, plugins, describe, --help, --version.

namespace furrow::runtime {

/// Exit codes, documented in the README.
enum ExitCode : int {
  kExitOk = 0,
  kExitUsage = 2,          ///< Bad command line.
  kExitConfig = 3,         ///< Config file unreadable or invalid.
  kExitPluginLoad = 4,     ///< A plugin could not be found, opened, checked or created.
  kExitPluginSetup = 5,    ///< A plugin's configure() or activate() failed.
  kExitRuntimeFault = 6,   ///< The run stopped on a fault (plugin fault with no fallback left).
  kExitInterrupted = 7,    ///< SIGINT / SIGTERM: safe stop sent, logs flushed.
  kExitSensorTimeout = 8,  ///< No fresh sensor data for run.sensor_timeout_s: safe stop sent.
  kExitRunsFailed = 9,     ///< furrow sweep: the sweep finished, some of its runs did not exit 0.
  kExitResultsTool = 10,   ///< compare/plot: python3, matplotlib or their scripts missing.
  kExitRunData = 11,       ///< compare/plot: a run directory's file or column missing/malformed.
};

int run_cli(int argc, char** argv);

}  // namespace furrow::runtime
