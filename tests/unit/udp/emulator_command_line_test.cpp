// furrow-vehicle-emulator's command line and setup: flags, their errors, and how they combine
// with the scenario file.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "emulator_options.hpp"
#include "emulator_setup.hpp"

namespace furrow::emulator {
namespace {

TEST(EmulatorCommandLine, ReadsEveryFlag) {
  const CommandLineResult parsed = parse_command_line(
      {"--bind", "127.0.0.1:47010", "--peer", "10.0.0.2:47011", "--config", "x.toml",
       "--duration-s", "12.5", "--seed", "42", "--sensor-rate-hz", "10", "--physics-rate-hz", "100",
       "--command-timeout-s", "0.5", "--truth-log", "/tmp/t.csv"});
  ASSERT_TRUE(parsed.error.empty()) << parsed.error;
  const CommandLine& options = parsed.options;
  EXPECT_EQ(options.bind, (udp::Ipv4Endpoint{0x7F000001, 47010}));
  EXPECT_EQ(options.peer, (udp::Ipv4Endpoint{0x0A000002, 47011}));
  EXPECT_EQ(options.config, "x.toml");
  EXPECT_EQ(options.duration_s, 12.5);
  EXPECT_EQ(options.seed, 42u);
  EXPECT_EQ(options.sensor_rate_hz, 10.0);
  EXPECT_EQ(options.physics_rate_hz, 100.0);
  EXPECT_EQ(options.command_timeout_s, 0.5);
  EXPECT_EQ(options.truth_log, "/tmp/t.csv");
  EXPECT_FALSE(options.help);
  EXPECT_TRUE(parse_command_line({"--help"}).options.help);
}

TEST(EmulatorCommandLine, NamesTheFlagAndTheValueItRejects) {
  EXPECT_EQ(parse_command_line({"--bind", "300.1.2.3:5"}).error,
            "--bind: '300.1.2.3:5' is not an IPv4 address and port (a.b.c.d:port)");
  EXPECT_EQ(parse_command_line({"--peer", "127.0.0.1:70000"}).error,
            "--peer: '127.0.0.1:70000' is not an IPv4 address and port (a.b.c.d:port)");
  EXPECT_EQ(parse_command_line({"--peer", "127.0.0.1"}).error,
            "--peer: '127.0.0.1' is not an IPv4 address and port (a.b.c.d:port)");
  EXPECT_EQ(parse_command_line({"--duration-s", "-1"}).error,
            "--duration-s: '-1' is not a number >= 0");
  EXPECT_EQ(parse_command_line({"--command-timeout-s", "0"}).error,
            "--command-timeout-s: '0' is not a number > 0");
  EXPECT_EQ(parse_command_line({"--seed", "x"}).error, "--seed: 'x' is not a non-negative integer");
  EXPECT_EQ(parse_command_line({"--seed"}).error, "--seed: needs a value");
  EXPECT_EQ(parse_command_line({"--fast", "1"}).error, "unknown option '--fast'");
  EXPECT_EQ(parse_command_line({"stray"}).error, "unexpected argument 'stray'");
}

TEST(EmulatorSetup, UsesTheScenarioAndLetsTheCommandLineOverrideIt) {
  CommandLine options;
  options.config = std::string(FURROW_SOURCE_DIR) + "/configs/scenarios/figure8_wet.toml";
  options.command_timeout_s = 0.25;
  options.bind = udp::Ipv4Endpoint{0x7F000001, 47020};
  const SetupResult loaded = load_setup(options);
  ASSERT_TRUE(loaded.setup) << (loaded.errors.empty() ? "" : loaded.errors.front());
  const EmulatorSetup& setup = *loaded.setup;
  EXPECT_EQ(setup.settings.bind, (udp::Ipv4Endpoint{0x7F000001, 47020}));
  EXPECT_EQ(setup.settings.peer, (udp::Ipv4Endpoint{0x7F000001, 47001}));  // default
  EXPECT_EQ(setup.settings.command_timeout_s, 0.25);
  EXPECT_EQ(setup.settings.sensor_rate_hz, 5.0);
  EXPECT_EQ(setup.seed, 7u);  // the scenario's [run].seed
  EXPECT_EQ(setup.vehicle.hydrostat_gain_mps_per_pct, 0.016);
  // Figure-8 with L = 20 m, R = 6 m, two laps at 1 m/s: 2 (2 L + R (pi + 2 atan(2 R / L))).
  const double lap_m = 2 * 20.0 + 2 * 6.0 * (std::numbers::pi + 2 * std::atan(2 * 6.0 / 20.0));
  EXPECT_NEAR(setup.reference->duration_s(), 2 * lap_m, 1e-9);
  EXPECT_TRUE(setup.sim_parameters.contains("noise.position_m"));
}

TEST(EmulatorSetup, RefusesAConfigWhoseHardwareIsNotTheSim) {
  CommandLine options;
  options.config = std::string(FURROW_SOURCE_DIR) + "/configs/field_ekf_pure_pursuit.toml";
  const SetupResult loaded = load_setup(options);
  EXPECT_FALSE(loaded.setup);
  ASSERT_EQ(loaded.errors.size(), 1u);
  EXPECT_NE(loaded.errors.front().find("hardware.type: the emulator runs the simulated vehicle"),
            std::string::npos)
      << loaded.errors.front();
}

TEST(EmulatorSetup, RunsOnDefaultsWithoutAConfig) {
  const SetupResult loaded = load_setup(CommandLine{});
  ASSERT_TRUE(loaded.setup) << (loaded.errors.empty() ? "" : loaded.errors.front());
  EXPECT_EQ(loaded.setup->settings.bind, (udp::Ipv4Endpoint{0, 47000}));
  EXPECT_EQ(loaded.setup->settings.command_timeout_s, 1.0);
  EXPECT_GT(loaded.setup->reference->duration_s(), 0.0);
}

TEST(EmulatorSetup, RefusesAPhysicsRateBelowTheSensorRate) {
  CommandLine options;
  options.physics_rate_hz = 2.0;
  const SetupResult loaded = load_setup(options);
  EXPECT_FALSE(loaded.setup);
  ASSERT_EQ(loaded.errors.size(), 1u);
  EXPECT_EQ(loaded.errors.front(),
            "the physics rate (2.0 Hz) must be at least the sensor rate (5.0 Hz)");
}

}  // namespace
}  // namespace furrow::emulator
