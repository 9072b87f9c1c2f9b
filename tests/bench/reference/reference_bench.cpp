// Sampling a reference is on every controller tick (once per horizon node), building one is
// setup: both are measured here.

#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "furrow/reference/csv_reference.hpp"
#include "furrow/reference/figure8_reference.hpp"

namespace furrow::reference {
namespace {

// A controller's horizon: 15 nodes 0.2 s apart, starting anywhere on the figure.
void sample_horizon(benchmark::State& state, const Reference& ref) {
  double start_s = 0.0;
  for (auto _ : state) {
    for (int k = 0; k < 15; ++k) {
      benchmark::DoNotOptimize(ref.at(start_s + 0.2 * k));
    }
    start_s += 1.37;
    if (start_s > ref.duration_s()) start_s -= ref.duration_s();
  }
  state.SetItemsProcessed(state.iterations() * 15);
}

void BM_Figure8At(benchmark::State& state) {
  const Figure8Reference ref(Figure8Options{}, model::VehicleConstants{});
  sample_horizon(state, ref);
}
BENCHMARK(BM_Figure8At);

void BM_CsvAt(benchmark::State& state) {
  const Figure8Reference figure8(Figure8Options{}, model::VehicleConstants{});
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() /
      ("furrow_reference_bench_" + std::to_string(::getpid()) + ".csv");
  if (!write_csv(figure8, 0.01, path)) {
    state.SkipWithError("cannot write the CSV file");
    return;
  }
  Result<CsvReference> csv = CsvReference::load(path);
  std::filesystem::remove(path);
  if (!csv) {
    state.SkipWithError(csv.error().c_str());
    return;
  }
  sample_horizon(state, csv.value());
}
BENCHMARK(BM_CsvAt);

void BM_Figure8Build(benchmark::State& state) {
  Figure8Options options;
  options.laps = static_cast<int>(state.range(0));
  for (auto _ : state) {
    benchmark::DoNotOptimize(Figure8Reference::create(options, model::VehicleConstants{}));
  }
}
BENCHMARK(BM_Figure8Build)->Arg(1)->Arg(10)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace furrow::reference

BENCHMARK_MAIN();
