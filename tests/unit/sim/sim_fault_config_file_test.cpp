// `[hardware.faults]` written as docs/sim.md "Faults" shows it passes the strict config loader
// and configures the sim with the faults written; a bad fault is a config error with its
// file:line:col and key path, found by the loader (so `furrow check` refuses it too).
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

struct Validated {
  runtime::ParameterSet parameters;
  std::vector<runtime::ConfigError> errors;
};

Validated validate(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / name;
  std::ofstream(path) << text;
  const runtime::ConfigLoadResult loaded = runtime::ConfigDocument::load(path);
  Validated result;
  EXPECT_TRUE(loaded.errors.empty()) << loaded.errors.front().to_string();
  if (!loaded.document) return result;
  const std::string_view reserved[] = {"type"};
  result.parameters =
      loaded.document->validate("hardware", sim_parameter_schema(), result.errors, reserved);
  std::filesystem::remove(path);
  return result;
}

TEST(SimFaultConfigFile, TheDocumentedExampleLoadsAndConfiguresEveryFaultClass) {
  const Validated validated = validate("furrow_sim_fault_config_test.toml", R"(
[hardware]
type = "sim"

[hardware.faults]
sensors = [
  { start_s = 20.0, duration_s = 2.0, channel = "v", mode = "nan" },
  { start_s = 30.0, duration_s = 1.0, channel = "gnss", mode = "frozen" },
]
io_failures = [ { start_s = 40.0, duration_s = 0.6, call = "read" } ]
io_latency = [ { start_s = 50.0, duration_s = 1.0, call = "write", latency_s = 0.05 } ]
actuators = [ { start_s = 60.0, duration_s = 5.0, actuator = "tractor_steering", mode = "stuck" } ]
traction_losses = [ { start_s = 70.0, duration_s = 4.0, mu = 0.2 } ]
)");
  ASSERT_TRUE(validated.errors.empty()) << validated.errors.front().to_string();
  SimSettings settings;
  const runtime::Status read = read_sim_settings(validated.parameters, settings);
  ASSERT_TRUE(read.is_ok()) << read.message();
  const FaultSettings& faults = settings.faults;
  ASSERT_EQ(faults.sensors.size(), 2u);
  EXPECT_EQ(faults.sensors[0].channel_mask, 1u << model::output::v);
  EXPECT_EQ(faults.sensors[0].mode, SensorFaultMode::nan);
  EXPECT_EQ(faults.sensors[1].channel_mask, 0b1111u);
  EXPECT_EQ(faults.sensors[1].mode, SensorFaultMode::frozen);
  ASSERT_EQ(faults.failures.size(), 1u);
  EXPECT_EQ(faults.failures[0].call, IoCall::read);
  EXPECT_EQ(faults.failures[0].window.duration_s, 0.6);
  ASSERT_EQ(faults.latencies.size(), 1u);
  EXPECT_EQ(faults.latencies[0].call, IoCall::write);
  EXPECT_EQ(faults.latencies[0].latency_s, 0.05);
  ASSERT_EQ(faults.actuators.size(), 1u);
  EXPECT_EQ(faults.actuators[0].actuator, ActuatorId::tractor_steering);
  EXPECT_EQ(faults.actuators[0].mode, ActuatorFaultMode::stuck);
  ASSERT_EQ(faults.traction_losses.size(), 1u);
  EXPECT_EQ(faults.traction_losses[0].ceiling.mu, 0.2);
  EXPECT_EQ(faults.traction_losses[0].ceiling.kappa, 0.3);  // The default ceiling.

  const testing::StraightLineReference reference(0.0, 0.0, 0.0, 1.0);
  SimulatedVehicle vehicle;
  const runtime::Status status =
      vehicle.configure(validated.parameters, testing::make_context(reference));
  EXPECT_TRUE(status.is_ok()) << status.message();
}

TEST(SimFaultConfigFile, EachBadFaultIsReportedAtItsPlaceWithItsKey) {
  const Validated validated = validate("furrow_sim_fault_config_bad_test.toml",
                                       "[hardware]\n"
                                       "type = \"sim\"\n"
                                       "[hardware.faults]\n"
                                       "sensors = [ { start_s = 1.0, duration_s = 1.0, "
                                       "channel = \"speed\", mode = \"nan\" } ]\n"
                                       "io_failures = [ { start_s = 1.0, call = \"read\" } ]\n"
                                       "io_latency = [ { start_s = 1.0, duration_s = 1.0, "
                                       "call = \"write\", latency_s = 20.0 } ]\n"
                                       "actuators = [ { start_s = -1.0, duration_s = 1.0, "
                                       "actuator = \"hydrostat\", mode = \"stuck\", "
                                       "value = 3 } ]\n");
  ASSERT_EQ(validated.errors.size(), 5u);
  const auto& e = validated.errors;
  EXPECT_EQ(e[0].to_string().substr(e[0].to_string().find(':')),
            ":4:58: hardware.faults.sensors[0].channel: \"speed\" is not one of: \"xt\", \"yt\", "
            "\"xi\", \"yi\", \"v\", \"delta_t\", \"delta_i\", \"hp\", \"beta\", \"gnss\", "
            "\"all\"");
  EXPECT_EQ(e[1].key_path, "hardware.faults.io_failures[0].duration_s");
  EXPECT_EQ(e[1].where.line, 5);
  EXPECT_EQ(e[2].key_path, "hardware.faults.io_latency[0].latency_s");
  EXPECT_EQ(e[2].message, "value 20 is out of range [0, 10]");
  EXPECT_EQ(e[2].where.line, 6);
  EXPECT_EQ(e[3].key_path, "hardware.faults.actuators[0].start_s");
  EXPECT_EQ(e[3].message, "value -1 is below the minimum 0");
  EXPECT_EQ(e[4].key_path, "hardware.faults.actuators[0].value");
  EXPECT_EQ(e[4].where.line, 7);
}

}  // namespace
}  // namespace furrow::sim
