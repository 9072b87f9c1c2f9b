// `furrow sweep` throughput: the envelope (configs/sweeps/envelope.toml, its 72 cells) with one
// seed, run by the furrow binary with --jobs 1 and 2. The counter runs_per_s_per_core is the
// figure the whole 10-seed envelope's time follows from (720 runs / (rate x cores)).
//   build/release/bench/sweep_bench
#include <benchmark/benchmark.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

constexpr double kEnvelopeCells = 72.0;

void BM_EnvelopeSweep(benchmark::State& state) {
  const auto jobs = state.range(0);
  const std::filesystem::path directory =
      std::filesystem::temp_directory_path() / ("furrow_sweep_bench_" + std::to_string(jobs));
  std::filesystem::create_directories(directory);
  const std::string sweep = (directory / "envelope_1_seed.toml").string();
  std::ofstream(sweep) << "scenario = \"" << FURROW_SOURCE_DIR
                       << "/configs/sweeps/envelope.toml\"\nseeds = [7]\n";
  const std::string command = std::string(FURROW_BINARY) + " sweep " + sweep + " --out " +
                              (directory / "out").string() + " --no-progress --jobs " +
                              std::to_string(jobs) + " > " + (directory / "sweep.log").string();
  for (auto _ : state) {
    const int status = std::system(command.c_str());
    // 9: runs that failed are still runs done (the envelope has cells that leave the track).
    if (!WIFEXITED(status) || (WEXITSTATUS(status) != 0 && WEXITSTATUS(status) != 9)) {
      state.SkipWithError("furrow sweep failed");
      break;
    }
  }
  const double runs = kEnvelopeCells * static_cast<double>(state.iterations());
  state.counters["runs_per_s"] = benchmark::Counter(runs, benchmark::Counter::kIsRate);
  state.counters["runs_per_s_per_core"] =
      benchmark::Counter(runs / static_cast<double>(jobs), benchmark::Counter::kIsRate);
  std::filesystem::remove_all(directory);
}
BENCHMARK(BM_EnvelopeSweep)->Arg(1)->Arg(2)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
