// A [hardware] table written as docs/sim.md shows it passes the strict config loader against
// the sim's schema and configures the vehicle with the values written.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string_view>

#include "furrow/runtime/config.hpp"
#include "furrow/sim/sim_config.hpp"
#include "furrow/sim/simulated_vehicle.hpp"
#include "sim_test_support.hpp"

namespace furrow::sim {
namespace {

std::filesystem::path write_config(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / name;
  std::ofstream(path) << text;
  return path;
}

TEST(SimConfigFile, TheDocumentedExampleLoadsAndConfiguresTheVehicle) {
  const auto path = write_config("furrow_sim_config_file_test.toml", R"(
[hardware]
type = "sim"
initial_offset_lateral_m = 0.5
actuators.tractor_steering.rate_limit_rad_per_s = 0.4

[hardware.traction]
mode = "patches"
patch_transition_m = 2.0
patches = [
  { x_min_m = 10.0, x_max_m = 25.0, y_min_m = -5.0, y_max_m = 5.0, mu = 0.7, kappa = 0.8, eta = 0.75 },
  { shape = "circle", center_x_m = -8.0, center_y_m = 3.0, radius_m = 4.0, mu = 0.5, kappa = 0.6, eta = 0.6 },
]

[hardware.gnss]
dropouts = [ { start_s = 40.0, duration_s = 3.0 } ]
outliers = [ { start_s = 60.0, duration_s = 1.0, offset_m = 2.0 } ]
)");
  const runtime::ConfigLoadResult loaded = runtime::ConfigDocument::load(path);
  ASSERT_TRUE(loaded.errors.empty()) << loaded.errors.front().to_string();
  std::vector<runtime::ConfigError> errors;
  const std::string_view reserved[] = {"type"};
  const runtime::ParameterSet parameters =
      loaded.document->validate("hardware", sim_parameter_schema(), errors, reserved);
  ASSERT_TRUE(errors.empty()) << errors.front().to_string();

  SimSettings settings;
  ASSERT_TRUE(read_sim_settings(parameters, settings).is_ok());
  EXPECT_EQ(settings.initial_offset_lateral_m, 0.5);
  EXPECT_EQ(settings.actuators.tractor_steering.rate_limit_per_s, 0.4);
  EXPECT_EQ(settings.actuators.trailer_steering.rate_limit_per_s, 0.5);
  EXPECT_EQ(settings.traction.mode, TractionMode::patches);
  ASSERT_EQ(settings.traction.patches.size(), 2u);
  EXPECT_EQ(settings.traction.patches[0].x_max_m, 25.0);
  EXPECT_EQ(settings.traction.patches[1].shape, TractionPatch::Shape::circle);
  EXPECT_EQ(settings.traction.patches[1].radius_m, 4.0);
  ASSERT_EQ(settings.gnss_dropouts.size(), 1u);
  EXPECT_EQ(settings.gnss_dropouts[0].duration_s, 3.0);
  ASSERT_EQ(settings.gnss_outliers.size(), 1u);
  EXPECT_EQ(settings.gnss_outliers[0].offset_m, 2.0);

  const testing::StraightLineReference reference(0.0, 0.0, 0.0, 1.0);
  SimulatedVehicle vehicle;
  const runtime::Status status = vehicle.configure(parameters, testing::make_context(reference));
  EXPECT_TRUE(status.is_ok()) << status.message();
  std::filesystem::remove(path);
}

TEST(SimConfigFile, AMisspelledKeyIsReportedWithItsLocation) {
  const auto path =
      write_config("furrow_sim_config_misspelled_test.toml",
                   "[hardware]\ntype = \"sim\"\n\n[hardware.noise]\nposition = 0.1\n");
  const runtime::ConfigLoadResult loaded = runtime::ConfigDocument::load(path);
  ASSERT_TRUE(loaded.errors.empty());
  std::vector<runtime::ConfigError> errors;
  const std::string_view reserved[] = {"type"};
  (void)loaded.document->validate("hardware", sim_parameter_schema(), errors, reserved);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].key_path, "hardware.noise.position");
  EXPECT_EQ(errors[0].where.line, 5);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace furrow::sim
