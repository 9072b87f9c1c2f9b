// furrow-vehicle-emulator's command line and setup: flags, their errors, and how they combine
// with the scenario file.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "emulator_options.hpp"
#include "emulator_setup.hpp"
#include "furrow/udp/link_security.hpp"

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
  options.insecure = true;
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
  options.insecure = true;
  const SetupResult loaded = load_setup(options);
  EXPECT_FALSE(loaded.setup);
  ASSERT_EQ(loaded.errors.size(), 1u);
  EXPECT_NE(loaded.errors.front().find("hardware.type: the emulator runs the simulated vehicle"),
            std::string::npos)
      << loaded.errors.front();
}

TEST(EmulatorSetup, RunsOnDefaultsWithoutAConfig) {
  CommandLine options;
  options.insecure = true;
  const SetupResult loaded = load_setup(options);
  ASSERT_TRUE(loaded.setup) << (loaded.errors.empty() ? "" : loaded.errors.front());
  EXPECT_TRUE(loaded.setup->settings.security.insecure());
  EXPECT_EQ(loaded.setup->settings.bind, (udp::Ipv4Endpoint{0, 47000}));
  EXPECT_EQ(loaded.setup->settings.command_timeout_s, 1.0);
  EXPECT_GT(loaded.setup->reference->duration_s(), 0.0);
}

TEST(EmulatorSetup, RefusesAPhysicsRateBelowTheSensorRate) {
  CommandLine options;
  options.physics_rate_hz = 2.0;
  options.insecure = true;
  const SetupResult loaded = load_setup(options);
  EXPECT_FALSE(loaded.setup);
  ASSERT_EQ(loaded.errors.size(), 1u);
  EXPECT_EQ(loaded.errors.front(),
            "the physics rate (2.0 Hz) must be at least the sensor rate (5.0 Hz)");
}

TEST(EmulatorCommandLine, TakesTheKeyInsecureAndGenerateKeyFlags) {
  const CommandLineResult parsed =
      parse_command_line({"--key", "k.key", "--insecure", "--generate-key", "new.key"});
  ASSERT_EQ(parsed.error, "");
  EXPECT_EQ(parsed.options.key_file, "k.key");
  EXPECT_TRUE(parsed.options.insecure);
  EXPECT_EQ(parsed.options.generate_key, "new.key");
  EXPECT_EQ(parse_command_line({"--key"}).error, "--key: needs a value");
}

TEST(EmulatorSetup, RefusesToStartWithoutAKeyOrInsecure) {
  const SetupResult loaded = load_setup(CommandLine{});
  EXPECT_FALSE(loaded.setup);
  ASSERT_EQ(loaded.errors.size(), 1u);
  EXPECT_EQ(loaded.errors.front(),
            "--key: missing: the link key file the core's hardware.key_file names (wire "
            "protocol v2; or [emulator].key_file), or --insecure for the unauthenticated v1");
}

TEST(EmulatorSetup, LoadsAGeneratedKeyAndRefusesItOnceOthersMayReadIt) {
  const std::filesystem::path file = std::filesystem::temp_directory_path() /
                                     ("furrow-emulator-key-" + std::to_string(::getpid()));
  std::filesystem::remove(file);
  ASSERT_TRUE(udp::generate_link_key_file(file).is_ok());
  EXPECT_EQ(std::filesystem::status(file).permissions(),
            std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);
  const runtime::Status again = udp::generate_link_key_file(file);
  EXPECT_EQ(again.message(), file.string() +
                                 ": cannot create: File exists (an existing key is never "
                                 "overwritten)");
  CommandLine options;
  options.key_file = file;
  SetupResult loaded = load_setup(options);
  ASSERT_TRUE(loaded.setup) << (loaded.errors.empty() ? "" : loaded.errors.front());
  EXPECT_FALSE(loaded.setup->settings.security.insecure());

  std::filesystem::permissions(file, std::filesystem::perms::group_read,
                               std::filesystem::perm_options::add);
  loaded = load_setup(options);
  EXPECT_FALSE(loaded.setup);
  ASSERT_EQ(loaded.errors.size(), 1u);
  EXPECT_EQ(loaded.errors.front(), "--key: " + file.string() +
                                       ": readable or writable by group or others (mode 0640); "
                                       "a key must be private: chmod 600 " +
                                       file.string());
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace furrow::emulator
