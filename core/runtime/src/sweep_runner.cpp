#include "sweep_runner.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

extern char** environ;

namespace furrow::runtime {

namespace {

using Clock = std::chrono::steady_clock;

/// One line on stderr: bar, runs done, failed, elapsed and estimated time left.
class SweepProgress {
 public:
  SweepProgress(bool wanted, std::size_t total)
      : enabled_(wanted && total > 0 && ::isatty(STDERR_FILENO) == 1), total_(total) {}

  void update(std::size_t done, std::size_t failed) {
    if (!enabled_) return;
    const double elapsed_s = std::chrono::duration<double>(Clock::now() - start_).count();
    const double left_s =
        done ? elapsed_s / static_cast<double>(done) * static_cast<double>(total_ - done) : 0.0;
    constexpr std::size_t kWidth = 30;
    std::string bar(kWidth, '.');
    for (std::size_t i = 0; i < done * kWidth / total_; ++i) bar[i] = '#';
    std::fprintf(stderr, "\r[%s] %zu/%zu runs, %zu failed, %s elapsed, ETA %s ", bar.c_str(), done,
                 total_, failed, clock_text(elapsed_s).c_str(),
                 done ? clock_text(left_s).c_str() : "-");
    std::fflush(stderr);
  }
  void finish() {
    if (enabled_) std::fputc('\n', stderr);
  }

 private:
  static std::string clock_text(double seconds) {
    const long whole = static_cast<long>(seconds + 0.5);
    char text[32];
    std::snprintf(text, sizeof text, "%ld:%02ld", whole / 60, whole % 60);
    return text;
  }

  bool enabled_;
  std::size_t total_;
  Clock::time_point start_ = Clock::now();
};

std::vector<std::string> run_arguments(const SweepCell& cell, const SweepRun& run,
                                       const std::filesystem::path& directory,
                                       const SweepRunnerOptions& options) {
  std::vector<std::string> arguments = {options.furrow_binary.string(),
                                        "run",
                                        cell.config.string(),
                                        "--out",
                                        directory.string(),
                                        "--force",  // Its output.txt is already there.
                                        "--quiet"};
  for (const SweepOverride& o : cell.overrides) {
    arguments.push_back("--set");
    arguments.push_back(o.text);
  }
  for (const std::string& last :
       {"run.seed=" + std::to_string(run.seed), std::string("run.progress=false")}) {
    arguments.push_back("--set");
    arguments.push_back(last);
  }
  return arguments;
}

/// Starts one run with stdout and stderr in its directory's output.txt; -1 when it cannot.
pid_t start_run(const std::vector<std::string>& arguments, const std::filesystem::path& directory) {
  std::error_code error;
  std::filesystem::create_directories(directory, error);
  std::filesystem::remove(directory / "summary.json", error);  // No stale result of a rerun.
  std::vector<char*> argv;
  for (const std::string& argument : arguments) argv.push_back(const_cast<char*>(argument.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  const std::string output = (directory / "output.txt").string();
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, output.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = -1;
  const int failed = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return failed ? -1 : pid;
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream file(path);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

SweepRow finished_row(const SweepPlan& plan, const SweepRun& run, int exit_status,
                      const std::filesystem::path& directory) {
  const SweepCell& cell = plan.cells[run.cell];
  SweepRow row{run.index,     cell.index,      cell.strategy,
               cell.scenario, cell.key_values, run.seed,
               exit_status,   cell.reachable,  {}};
  std::error_code error;
  if (std::filesystem::exists(directory / "summary.json", error)) {
    auto leaves = json_numeric_leaves(read_text(directory / "summary.json"));
    if (leaves) row.leaves = std::move(*leaves);
    // The seed has its own column already.
    std::erase_if(row.leaves, [](const JsonLeaf& leaf) { return leaf.path == "seed"; });
  }
  return row;
}

int exit_status_of(int wait_status) {
  if (WIFEXITED(wait_status)) return WEXITSTATUS(wait_status);
  if (WIFSIGNALED(wait_status)) return 128 + WTERMSIG(wait_status);
  return 255;
}

}  // namespace

std::filesystem::path run_directory(const std::filesystem::path& output_directory,
                                    const SweepCell& cell, std::uint64_t seed) {
  char cell_text[16];
  std::snprintf(cell_text, sizeof cell_text, "%04zu", cell.index);
  return output_directory / "runs" /
         (std::string(cell_text) + "-" + cell.strategy + "-" + cell.scenario) /
         ("seed-" + std::to_string(seed));
}

namespace {

/// The children running and the rows of those finished, by run index.
struct SweepState {
  std::map<pid_t, const SweepRun*> running;
  std::map<std::size_t, SweepRow> rows;
  std::size_t failed = 0;
};

void launch(const SweepPlan& plan, const SweepRun& run, const SweepRunnerOptions& options,
            SweepState& state) {
  const SweepCell& cell = plan.cells[run.cell];
  const auto directory = run_directory(options.output_directory, cell, run.seed);
  const pid_t pid = start_run(run_arguments(cell, run, directory, options), directory);
  if (pid >= 0) {
    state.running.emplace(pid, &run);
    return;
  }
  state.rows.emplace(run.index, finished_row(plan, run, 127, directory));
  ++state.failed;
}

/// Waits for one child; false when none is left to wait for.
bool collect_one(const SweepPlan& plan, const SweepRunnerOptions& options,
                 const std::atomic<bool>& stop_requested, bool& children_told, SweepState& state) {
  int status = 0;
  const pid_t pid = waitpid(-1, &status, 0);
  if (pid < 0) {
    if (errno != EINTR) return false;
    // A stop request: a terminal's children got it too; the others are told here.
    if (stop_requested.load() && !children_told) {
      for (const auto& [child, run] : state.running) kill(child, SIGTERM);
      children_told = true;
    }
    return true;
  }
  const auto found = state.running.find(pid);
  if (found == state.running.end()) return true;
  const SweepRun& run = *found->second;
  state.running.erase(found);
  const int exit_status = exit_status_of(status);
  if (exit_status != 0) ++state.failed;
  const auto directory = run_directory(options.output_directory, plan.cells[run.cell], run.seed);
  state.rows.emplace(run.index, finished_row(plan, run, exit_status, directory));
  return true;
}

}  // namespace

std::vector<SweepRow> run_sweep(const SweepPlan& plan, const std::vector<SweepRun>& runs,
                                const SweepRunnerOptions& options,
                                const std::atomic<bool>& stop_requested) {
  SweepState state;
  SweepProgress progress(options.progress, runs.size());
  const std::size_t jobs = std::max<std::size_t>(1, options.jobs);
  std::size_t next = 0;
  bool children_told = false;
  progress.update(0, 0);
  while (true) {
    while (!stop_requested.load() && next < runs.size() && state.running.size() < jobs) {
      launch(plan, runs[next++], options, state);
    }
    if (state.running.empty()) {
      if (stop_requested.load() || next >= runs.size()) break;
      continue;  // Every launch of this round failed; the next round starts more.
    }
    if (!collect_one(plan, options, stop_requested, children_told, state)) break;
    progress.update(state.rows.size(), state.failed);
  }
  progress.finish();
  std::vector<SweepRow> ordered;
  for (auto& [index, row] : state.rows) ordered.push_back(std::move(row));
  return ordered;
}

}  // namespace furrow::runtime
