// Fuzz target: any bytes as a CSV reference file. Loading never crashes; a reference that
// loads has at least one row and gives finite points at, before and after its rows.
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "furrow/reference/csv_reference.hpp"
#include "fuzz_input_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace furrow;
  const auto path = fuzz::write_input_file(data, size, ".csv");
  auto loaded = reference::CsvReference::load(path);
  if (!loaded) return 0;
  const reference::CsvReference& csv = loaded.value();
  fuzz::require(csv.size() >= 1);
  const double start_s = csv.start_s();
  const double end_s = csv.duration_s();
  for (const double t : {start_s - 1.0, start_s, 0.5 * (start_s + end_s), end_s, end_s + 1.0}) {
    if (!std::isfinite(t)) continue;
    fuzz::require(csv.at(t).state.allFinite());
  }
  return 0;
}
