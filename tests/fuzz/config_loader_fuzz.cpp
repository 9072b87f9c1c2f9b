// Fuzz target: any bytes as a config file. Loading never crashes; a document that loads is
// validated against the core tables' and the sim's schemas (faults included) without crashing,
// every error names a place, and its TOML rendering loads again.
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "furrow/runtime/config.hpp"
#include "furrow/runtime/run_settings.hpp"
#include "furrow/sim/sim_config.hpp"
#include "fuzz_input_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace furrow;
  const auto path = fuzz::write_input_file(data, size, ".toml");
  const runtime::ConfigLoadResult loaded = runtime::ConfigDocument::load(path);
  fuzz::require(loaded.document != nullptr || !loaded.errors.empty());
  if (!loaded.document) return 0;
  const runtime::ConfigDocument& document = *loaded.document;

  std::vector<runtime::ConfigError> errors;
  const std::string_view tables[] = {"run", "vehicle", "reference", "hardware", "plugins"};
  document.check_top_level(tables, errors);
  (void)document.validate("run", runtime::run_schema(), errors);
  (void)document.validate("vehicle", runtime::vehicle_schema(), errors);
  (void)document.validate("reference", runtime::reference_schema(), errors);
  const std::string_view reserved[] = {"type"};
  const runtime::ParameterSet hardware =
      document.validate("hardware", sim::sim_parameter_schema(), errors, reserved);
  for (const runtime::ConfigError& error : errors) fuzz::require(!error.to_string().empty());
  if (errors.empty()) {
    sim::SimSettings settings;
    (void)sim::read_sim_settings(hardware, settings);
  }

  const std::string text = document.to_toml();
  const auto rendered = fuzz::write_input_file(reinterpret_cast<const std::uint8_t*>(text.data()),
                                               text.size(), ".toml");
  fuzz::require(runtime::ConfigDocument::load(rendered).document != nullptr);
  return 0;
}
