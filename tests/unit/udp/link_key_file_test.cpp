// Key files and the key_file / insecure choice: the exact refusals of the udp driver's
// configure() and of its table check (what `furrow check` and `furrow run` report).
#include <gtest/gtest.h>

#include <string>

#include "furrow/udp/link_security.hpp"
#include "furrow/udp/udp_settings.hpp"
#include "furrow/udp/udp_vehicle.hpp"
#include "udp_test_support.hpp"

namespace furrow::udp {
namespace {

using namespace testing;

runtime::Status configure_with(const std::string& key_file, bool insecure) {
  runtime::ParameterSet parameters = driver_parameters(free_port(), free_port());
  parameters.set("key_file", key_file);
  parameters.set("insecure", insecure);
  UdpVehicle vehicle;
  return vehicle.configure(parameters, hardware_context());
}

TEST(LinkKeyFile, APrivateKeyOfThirtyTwoBytesIsAccepted) {
  const std::string file = write_key_file(test_key(), "key-ok");
  EXPECT_TRUE(configure_with(file, false).is_ok());
  ::unlink(file.c_str());
}

TEST(LinkKeyFile, AKeyThatGroupOrOthersMayReadOrWriteIsRefused) {
  for (const mode_t mode : {0640, 0604, 0620, 0602, 0610}) {
    const std::string file = write_key_file(test_key(), "key-open", mode);
    char octal[8];
    std::snprintf(octal, sizeof(octal), "%04o", static_cast<unsigned>(mode));
    EXPECT_EQ(configure_with(file, false).message(),
              "hardware.key_file: " + file + ": readable or writable by group or others (mode " +
                  octal + "); a key must be private: chmod 600 " + file);
    ::unlink(file.c_str());
  }
}

TEST(LinkKeyFile, AMissingKeyOrOneOfTheWrongSizeIsRefused) {
  const std::string missing = "/nonexistent/furrow-link.key";
  EXPECT_EQ(configure_with(missing, false).message(),
            "hardware.key_file: " + missing +
                ": cannot open: No such file or directory; generate one with: "
                "furrow-vehicle-emulator --generate-key " +
                missing);
  const std::string small = write_key_file(test_key(), "key-small", 0600, 16);
  EXPECT_EQ(configure_with(small, false).message(),
            "hardware.key_file: " + small + ": 16 bytes, expected 32 (a key of 32 random bytes)");
  ::unlink(small.c_str());
  const std::string large = write_key_file(test_key(), "key-large", 0600, 33);
  EXPECT_EQ(configure_with(large, false).message(),
            "hardware.key_file: " + large + ": 33 bytes, expected 32 (a key of 32 random bytes)");
  ::unlink(large.c_str());
}

TEST(LinkKeyFile, NoKeyNeedsAnExplicitInsecureAndBothAtOnceAreRefused) {
  EXPECT_EQ(configure_with("", false).message(),
            "hardware.key_file: missing: wire protocol v2 authenticates every packet with a "
            "shared key file (or set insecure = true for the unauthenticated v1)");
  const std::string file = write_key_file(test_key(), "key-both");
  EXPECT_EQ(configure_with(file, true).message(),
            "hardware.insecure: true turns authentication off, but key_file is also given; "
            "remove one of them (key_file = \"\" for v1)");
  ::unlink(file.c_str());
  EXPECT_TRUE(configure_with("", true).is_ok());
}

TEST(LinkKeyFile, TheValidateHookRefusesTheSameAndResolvesAgainstTheConfigDirectory) {
  const std::string file = write_key_file(test_key(), "key-check", 0644);
  const std::filesystem::path path(file);
  runtime::ParameterSet values;
  values.set("key_file", path.filename().string());  // relative to the config's directory
  values.set("insecure", false);
  runtime::PluginContext context;
  context.config_directory = path.parent_path();
  const std::vector<runtime::ParameterIssue> issues = UdpVehicle::validate(values, context);
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].key, "key_file");
  EXPECT_EQ(issues[0].message, file +
                                   ": readable or writable by group or others (mode 0644); a "
                                   "key must be private: chmod 600 " +
                                   file);
  ::chmod(file.c_str(), 0600);
  EXPECT_TRUE(UdpVehicle::validate(values, context).empty());
  ::unlink(file.c_str());
}

}  // namespace
}  // namespace furrow::udp
