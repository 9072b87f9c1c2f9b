#include "sweep_command.hpp"

#include <chrono>
#include <iostream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "furrow/runtime/cli.hpp"
#include "stop_signals.hpp"
#include "sweep_manifest.hpp"
#include "sweep_merge.hpp"
#include "sweep_plan.hpp"
#include "sweep_runner.hpp"
#include "sweep_summary.hpp"

namespace furrow::runtime {

namespace {

namespace fs = std::filesystem;

struct SweepArguments {
  bool merge = false;
  bool check_only = false;
  std::vector<std::string> positionals;
  fs::path output_directory;
  std::size_t jobs = 0;  ///< 0: the core count.
  std::size_t shard = 1, shards = 1;
  bool progress = true;
  std::string error;
};

std::optional<std::size_t> positive_number(const std::string& text) {
  if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos ||
      text.size() > 9) {
    return std::nullopt;
  }
  const std::size_t value = std::stoul(text);
  return value > 0 ? std::optional<std::size_t>(value) : std::nullopt;
}

bool parse_shard(const std::string& text, SweepArguments& arguments) {
  const std::size_t slash = text.find('/');
  const auto shard = positive_number(text.substr(0, slash));
  const auto shards =
      slash == std::string::npos ? std::nullopt : positive_number(text.substr(slash + 1));
  if (!shard || !shards || *shard > *shards) {
    arguments.error = "--shard expects I/N with 1 <= I <= N, got '" + text + "'";
    return false;
  }
  arguments.shard = *shard;
  arguments.shards = *shards;
  return true;
}

/// The value of `--flag V` or `--flag=V` at argv[i] (advancing i), or nullopt.
std::optional<std::string> flag_value(int argc, char** argv, int& i, const std::string& flag,
                                      std::string& error) {
  const std::string argument = argv[i];
  if (argument == flag) {
    if (i + 1 >= argc) {
      error = flag + " needs a value";
      return std::nullopt;
    }
    return std::string(argv[++i]);
  }
  if (argument.rfind(flag + "=", 0) == 0) return argument.substr(flag.size() + 1);
  return std::nullopt;
}

SweepArguments parse_sweep_arguments(int argc, char** argv) {
  SweepArguments arguments;
  int first = 2;
  if (argc > 2 && std::string(argv[2]) == "merge") {
    arguments.merge = true;
    first = 3;
  }
  for (int i = first; i < argc && arguments.error.empty(); ++i) {
    const std::string argument = argv[i];
    if (auto out = flag_value(argc, argv, i, "--out", arguments.error)) {
      arguments.output_directory = *out;
    } else if (auto jobs = flag_value(argc, argv, i, "--jobs", arguments.error)) {
      const auto count = positive_number(*jobs);
      if (!count) arguments.error = "--jobs expects a positive integer, got '" + *jobs + "'";
      arguments.jobs = count.value_or(0);
    } else if (auto shard = flag_value(argc, argv, i, "--shard", arguments.error)) {
      parse_shard(*shard, arguments);
    } else if (!arguments.error.empty()) {
      break;
    } else if (argument == "--check" && !arguments.merge) {
      arguments.check_only = true;
    } else if (argument == "--no-progress") {
      arguments.progress = false;
    } else if (!argument.empty() && argument[0] == '-') {
      arguments.error = "unknown option " + argument;
    } else {
      arguments.positionals.push_back(argument);
    }
  }
  if (arguments.merge && (arguments.jobs || arguments.shards > 1) && arguments.error.empty()) {
    arguments.error = "sweep merge takes DIR... --out DIR only";
  }
  return arguments;
}

int usage(const std::string& message) {
  std::cerr << "furrow: " << message << "\n(see furrow --help)\n";
  return kExitUsage;
}

}  // namespace

int write_sweep_results(const fs::path& directory, const SweepTable& table,
                        const SweepManifest& manifest) {
  std::error_code error;
  fs::create_directories(directory, error);
  Status written = write_runs_csv(directory / "runs.csv", table);
  if (written) written = write_sweep_summaries(directory, table, manifest.sweep_file);
  if (written) written = write_manifest(directory, manifest);
  if (!written) {
    std::cerr << "furrow: " << written.message() << "\n";
    return kExitRuntimeFault;
  }
  return kExitOk;
}

namespace {

void print_outcome(const fs::path& directory, const SweepTable& table, double seconds) {
  std::size_t failed = 0, left = 0;
  for (const SweepRow& row : table.rows) {
    if (row.exit_status != 0) ++failed;
    const std::string* flag = row.leaf("left_track.left");
    if (flag && *flag == "1") ++left;
  }
  std::cout << "furrow sweep: " << table.rows.size() << " runs in " << seconds << " s, " << failed
            << " failed, " << left << " left the track\n  " << (directory / "runs.csv").string()
            << "\n  " << (directory / "summary.json").string() << "\n  "
            << (directory / "summary.md").string() << "\n";
}

int run_sweep_file(const SweepArguments& arguments, const fs::path& furrow_binary);

}  // namespace

int sweep_command(int argc, char** argv) {
  const SweepArguments arguments = parse_sweep_arguments(argc, argv);
  if (!arguments.error.empty()) return usage(arguments.error);
  if (arguments.merge) return merge_sweeps(arguments.positionals, arguments.output_directory);
  if (arguments.positionals.size() != 1) return usage("sweep needs exactly one SWEEP file");
  std::error_code error;
  fs::path binary = fs::read_symlink("/proc/self/exe", error);
  if (error) binary = argv[0];
  return run_sweep_file(arguments, binary);
}

namespace {

int run_sweep_file(const SweepArguments& arguments, const fs::path& furrow_binary) {
  const fs::path sweep_file = arguments.positionals.front();
  SweepSpecResult loaded = load_sweep_spec(sweep_file);
  for (const ConfigError& error : loaded.errors) std::cerr << error.to_string() << "\n";
  if (!loaded.spec) {
    std::cerr << "furrow: " << sweep_file.string() << ": " << loaded.errors.size()
              << (loaded.errors.size() == 1 ? " error" : " errors") << "\n";
    return kExitConfig;
  }
  SweepPlan plan = plan_sweep(*loaded.spec);
  const SweepCheck check = check_sweep_cells(plan);
  for (const std::string& error : check.errors) std::cerr << error << "\n";
  if (!check.errors.empty()) {
    std::cerr << "furrow: " << sweep_file.string() << ": " << check.errors.size()
              << (check.errors.size() == 1 ? " error" : " errors") << " in its cells\n";
    return check.exit_code;
  }
  const std::vector<SweepRun> runs = shard_runs(plan, arguments.shard, arguments.shards);
  if (arguments.check_only) {
    std::cout << sweep_file.string() << ": ok (" << plan.cells.size() << " cells, "
              << plan.runs.size() << " runs; shard " << arguments.shard << "/" << arguments.shards
              << ": " << runs.size() << " runs)\n";
    return kExitOk;
  }
  SweepRunnerOptions options;
  options.furrow_binary = furrow_binary;
  options.output_directory = arguments.output_directory.empty()
                                 ? fs::path("sweeps") / sweep_file.stem()
                                 : arguments.output_directory;
  options.jobs =
      arguments.jobs ? arguments.jobs : std::max(1u, std::thread::hardware_concurrency());
  options.progress = arguments.progress;
  const auto start = std::chrono::steady_clock::now();
  SweepTable table{plan.key_columns, {}};
  bool interrupted = false;
  {
    StopSignals signals;
    table.rows = run_sweep(plan, runs, options, signals.requested());
    interrupted = signals.requested().load();
  }
  const SweepManifest manifest{sweep_file.string(), plan.fingerprint, plan.runs.size(),
                               arguments.shard, arguments.shards};
  const int written = write_sweep_results(options.output_directory, table, manifest);
  if (written != kExitOk) return written;
  print_outcome(options.output_directory, table,
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  if (interrupted) return kExitInterrupted;
  for (const SweepRow& row : table.rows) {
    if (row.exit_status != 0) return kExitRunsFailed;
  }
  return kExitOk;
}

}  // namespace

}  // namespace furrow::runtime
