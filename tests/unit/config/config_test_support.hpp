#pragma once
// Shared by the config tests: fixture paths and a controller-like schema that exercises every
// parameter type and bound kind.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "furrow/runtime/config.hpp"
#include "furrow/runtime/parameters.hpp"

namespace furrow::runtime::config_test {

inline std::filesystem::path data_dir() {
  return std::filesystem::path(FURROW_SOURCE_DIR) / "tests/unit/config/data";
}

inline std::string fixture(const std::string& name) {
  return (data_dir() / name).string();
}

/// A file under the build tree, written fresh (for generated inputs).
inline std::string write_temp(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::path(FURROW_BINARY_DIR) / "tests/config_data";
  std::filesystem::create_directories(dir);
  const auto path = dir / name;
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
  return path.string();
}

/// Every error as "file:line:col: key: message".
inline std::vector<std::string> texts(const std::vector<ConfigError>& errors) {
  std::vector<std::string> out;
  for (const auto& error : errors) out.push_back(error.to_string());
  return out;
}

inline std::shared_ptr<const ConfigDocument> load_ok(const std::string& file,
                                                     const std::vector<std::string>& sets = {}) {
  ConfigLoadResult result = ConfigDocument::load(file, sets);
  EXPECT_TRUE(result.errors.empty()) << (result.errors.empty() ? "" : result.errors[0].to_string());
  EXPECT_NE(result.document, nullptr);
  return result.document;
}

inline std::shared_ptr<const ParameterSchema> phase_schema() {
  auto schema = std::make_shared<ParameterSchema>();
  schema->add({.key = "name", .type = ParameterType::string, .doc = "phase label"});
  schema->add({.key = "gain",
               .type = ParameterType::real,
               .default_value = 1.0,
               .minimum = 0.0,
               .maximum = 1.0,
               .doc = "feedback gain"});
  return schema;
}

/// Keys: horizon_s [0.5, 10], max_iterations >= 1, warm_start, solver in {rti, ipopt},
/// weights (3 reals >= 0), noise.position_m (required, >= 0), noise.heading_rad (<= 0.05),
/// phases (tables of name + gain), rate_limit_pct (<= 35).
inline ParameterSchema controller_schema() {
  ParameterSchema schema;
  schema.add({.key = "horizon_s",
              .type = ParameterType::real,
              .default_value = 2.0,
              .minimum = 0.5,
              .maximum = 10.0,
              .unit = "s",
              .doc = "prediction horizon"});
  schema.add({.key = "max_iterations",
              .type = ParameterType::integer,
              .default_value = std::int64_t{10},
              .minimum = 1.0,
              .doc = "solver iterations"});
  schema.add({.key = "warm_start",
              .type = ParameterType::boolean,
              .default_value = true,
              .doc = "shift the previous solution"});
  schema.add({.key = "solver",
              .type = ParameterType::string,
              .default_value = std::string("rti"),
              .choices = {"rti", "ipopt"},
              .doc = "NLP strategy"});
  schema.add({.key = "weights",
              .type = ParameterType::real_array,
              .default_value = std::vector<double>{1.0, 1.0, 1.0},
              .minimum = 0.0,
              .array_size = 3,
              .doc = "state weights"});
  schema.add({.key = "noise.position_m",
              .type = ParameterType::real,
              .minimum = 0.0,
              .unit = "m",
              .doc = "GNSS position noise standard deviation"});
  schema.add({.key = "noise.heading_rad",
              .type = ParameterType::real,
              .default_value = 0.05,
              .maximum = 0.05,
              .unit = "rad",
              .doc = "heading noise standard deviation"});
  schema.add({.key = "phases",
              .type = ParameterType::table_array,
              .default_value = std::vector<ParameterSet>{},
              .doc = "manoeuvre phases",
              .element_schema = phase_schema()});
  schema.add({.key = "rate_limit_pct",
              .type = ParameterType::real,
              .default_value = 10.0,
              .maximum = 35.0,
              .unit = "%",
              .doc = "hydrostat rate limit"});
  return schema;
}

}  // namespace furrow::runtime::config_test
