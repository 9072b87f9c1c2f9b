// The udp driver with wire protocol v2 on loopback, attacked from the gateway's own address
// (as a spoofing attacker would send): forged, replayed, other-session, truncated, oversized
// and flooding datagrams are dropped and counted, never delivered, and never shut out the
// real gateway; a correctly keyed packet of this run's session is accepted (the control).
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include "furrow/udp/udp_vehicle.hpp"
#include "udp_test_support.hpp"

namespace furrow::udp {
namespace {

using namespace testing;
namespace out = model::output;

class AuthenticatedLink : public ::testing::Test {
 protected:
  void SetUp() override {
    driver_port = free_port();
    gateway.driver = {kLoopback, driver_port};
    key_file = write_key_file(gateway.key, "link-auth");
    parameters = driver_parameters(driver_port, gateway.port());
    parameters.set("insecure", false);
    parameters.set("key_file", key_file);
  }
  void TearDown() override { ::unlink(key_file.c_str()); }

  /// Configures, activates (the gateway answers the hello with packet 1), reads packet 1.
  void start() {
    const runtime::Status configured = vehicle.configure(parameters, hardware_context());
    ASSERT_TRUE(configured.is_ok()) << configured.message();
    const runtime::Status activated =
        activate_keyed(vehicle, gateway, sample_sensor_packet(1, seconds_ns(1.0)));
    ASSERT_TRUE(activated.is_ok()) << activated.message();
    ASSERT_EQ(vehicle.read(0.0, measurement).code, runtime::TickCode::ok);
  }

  double diagnostic(const std::string& name) const {
    const std::vector<std::string> names = vehicle.diagnostic_names();
    std::vector<double> values(names.size());
    vehicle.diagnostics(values);
    return values[std::find(names.begin(), names.end(), name) - names.begin()];
  }

  std::uint16_t driver_port = 0;
  KeyedGateway gateway;
  std::string key_file;
  runtime::ParameterSet parameters;
  UdpVehicle vehicle;
  runtime::Measurement measurement;
};

TEST_F(AuthenticatedLink, AcceptsACorrectlyKeyedPacketOfThisSessionAndSignsItsCommands) {
  start();
  SensorPacket next = sample_sensor_packet(2, seconds_ns(1.2));
  next.outputs[out::v] = 0.5;
  gateway.send_genuine(next);
  settle();
  ASSERT_EQ(vehicle.read(0.2, measurement).code, runtime::TickCode::ok);
  EXPECT_EQ(measurement.values(out::v), 0.5);
  EXPECT_EQ(vehicle.counters().rx_ok, 2u);

  runtime::Command command;
  command.input << 0.1, -0.05, 55.0;
  ASSERT_EQ(vehicle.write(command).code, runtime::TickCode::ok);
  const Decoded<CommandPacket> sent = gateway.receive_keyed_command();
  ASSERT_TRUE(sent.ok()) << sent.message;
  EXPECT_EQ(sent.packet.mode, WireCommandMode::run);
  EXPECT_EQ(sent.packet.session, gateway.core_session);
  EXPECT_EQ(sent.packet.peer_session, gateway.session);
  EXPECT_EQ(sent.packet.sensor_sequence_echo, 2u);
  EXPECT_EQ(sent.packet.hp_pct, 55.0);
}

TEST_F(AuthenticatedLink, AnnouncesAFreshRandomSessionAtEveryActivation) {
  start();
  const std::uint64_t first_session = gateway.core_session;
  vehicle.deactivate();
  ASSERT_EQ(gateway.receive_keyed_command().packet.mode, WireCommandMode::safe_stop);
  ASSERT_TRUE(activate_keyed(vehicle, gateway, sample_sensor_packet(2, seconds_ns(1.2))).is_ok());
  EXPECT_NE(first_session, 0u);
  EXPECT_NE(gateway.core_session, 0u);
  EXPECT_NE(gateway.core_session, first_session);
}

TEST_F(AuthenticatedLink, ForgedPacketsAreCountedAndCannotMoveTheSequenceWindow) {
  start();
  SensorPacket forged = sample_sensor_packet(0x7FFF'0000, seconds_ns(1.1));
  forged.outputs[out::xt] += 5.0;  // the estimate would jump by 5 m
  forged.session = gateway.session;
  forged.peer_session = gateway.core_session;
  gateway.send_bytes(gateway.sign(forged, test_key(9)));  // another key
  std::vector<std::uint8_t> altered = gateway.genuine(sample_sensor_packet(3, seconds_ns(1.1)));
  altered[40] ^= 0x01;  // one bit of x^t, under a MAC that no longer fits
  gateway.send_bytes(altered);
  gateway.send_genuine(sample_sensor_packet(2, seconds_ns(1.2)));
  settle();
  ASSERT_EQ(vehicle.read(0.2, measurement).code, runtime::TickCode::ok);
  EXPECT_EQ(measurement.values(out::xt), 12.5);
  EXPECT_EQ(vehicle.counters().rx_bad_mac, 2u);
  EXPECT_EQ(vehicle.counters().rx_ok, 2u);
  EXPECT_EQ(diagnostic("rx_bad_mac"), 2.0);
  EXPECT_EQ(diagnostic("sensor_sequence"), 2.0);
  EXPECT_EQ(diagnostic("rx_last_reject"), static_cast<double>(CodecStatus::bad_mac));

  // The control: the same jump, correctly keyed, is accepted, and the next genuine packet is
  // then behind it. That is what a forgery must never achieve.
  gateway.send_genuine(forged);
  gateway.send_genuine(sample_sensor_packet(3, seconds_ns(1.4)));
  settle();
  ASSERT_EQ(vehicle.read(0.4, measurement).code, runtime::TickCode::ok);
  EXPECT_EQ(measurement.values(out::xt), 17.5);
  EXPECT_EQ(vehicle.counters().rx_out_of_order, 1u);
}

TEST_F(AuthenticatedLink, ReplayedPacketsAreDroppedAsDuplicates) {
  start();
  const std::vector<std::uint8_t> first = gateway.genuine(sample_sensor_packet(1, seconds_ns(1.0)));
  const std::vector<std::uint8_t> second =
      gateway.genuine(sample_sensor_packet(2, seconds_ns(1.2)));
  gateway.send_bytes(second);
  gateway.send_bytes(second);
  gateway.send_bytes(first);
  settle();
  EXPECT_EQ(vehicle.read(0.2, measurement).code, runtime::TickCode::ok);
  gateway.send_bytes(second);
  settle();
  // Nothing new: a replay is not news.
  EXPECT_EQ(vehicle.read(0.4, measurement).code, runtime::TickCode::degraded);
  EXPECT_EQ(vehicle.counters().rx_ok, 2u);
  EXPECT_EQ(vehicle.counters().rx_duplicate, 3u);
}

TEST_F(AuthenticatedLink, AuthenticPacketsOfAnotherSessionAreDropped) {
  start();
  SensorPacket old_gateway = sample_sensor_packet(5, seconds_ns(1.2));
  old_gateway.session = gateway.session + 1;  // a recording of an earlier gateway session
  old_gateway.peer_session = gateway.core_session;
  SensorPacket old_core = sample_sensor_packet(6, seconds_ns(1.2));
  old_core.session = gateway.session;
  old_core.peer_session = gateway.core_session ^ 1;  // answers an earlier run's core
  SensorPacket unanswered = sample_sensor_packet(7, seconds_ns(1.2));
  unanswered.session = gateway.session;
  unanswered.peer_session = 0;  // sent before any core was heard
  for (const SensorPacket& packet : {old_gateway, old_core, unanswered}) {
    gateway.send_bytes(gateway.sign(packet, gateway.key));
  }
  settle();
  EXPECT_EQ(vehicle.read(0.2, measurement).code, runtime::TickCode::degraded);
  EXPECT_EQ(vehicle.counters().rx_bad_session, 3u);
  EXPECT_EQ(diagnostic("rx_bad_session"), 3.0);
  gateway.send_genuine(sample_sensor_packet(2, seconds_ns(1.2)));
  settle();
  EXPECT_EQ(vehicle.read(0.4, measurement).code, runtime::TickCode::ok);
  EXPECT_EQ(diagnostic("sensor_sequence"), 2.0);
}

TEST_F(AuthenticatedLink, TruncatedAndOversizedDatagramsAreCountedAsSuch) {
  start();
  std::vector<std::uint8_t> bytes = gateway.genuine(sample_sensor_packet(2, seconds_ns(1.2)));
  gateway.send_bytes(std::span<const std::uint8_t>(bytes.data(), 100));
  gateway.send_bytes(std::span<const std::uint8_t>(bytes.data(), bytes.size() - 1));
  bytes.push_back(0);
  gateway.send_bytes(bytes);
  gateway.send_bytes(std::vector<std::uint8_t>(1000, 0x46));
  gateway.send_bytes(std::vector<std::uint8_t>(4000, 0x46));  // beyond the receive buffer
  settle();
  EXPECT_EQ(vehicle.read(0.2, measurement).code, runtime::TickCode::degraded);
  EXPECT_EQ(diagnostic("rx_truncated"), 2.0);
  EXPECT_EQ(diagnostic("rx_oversized"), 3.0);
  EXPECT_EQ(diagnostic("rx_malformed"), 0.0);
}

TEST_F(AuthenticatedLink, AFloodOfForgeriesIsCountedAndTheRealGatewayStillGetsThrough) {
  start();
  SensorPacket forged = sample_sensor_packet(2, seconds_ns(1.1));
  forged.session = gateway.session;
  forged.peer_session = gateway.core_session;
  constexpr int kFlood = 5000;
  for (int k = 0; k < kFlood; ++k) {
    forged.sequence = 100 + static_cast<std::uint32_t>(k);
    gateway.send_bytes(gateway.sign(forged, test_key(7)));
    // A tick every 500 datagrams; each one returns without a new packet.
    if (k % 500 == 499) EXPECT_NE(vehicle.read(0.0, measurement).code, runtime::TickCode::ok);
  }
  gateway.send_genuine(sample_sensor_packet(2, seconds_ns(1.2)));
  settle();
  ASSERT_EQ(vehicle.read(0.2, measurement).code, runtime::TickCode::ok);
  EXPECT_EQ(diagnostic("sensor_sequence"), 2.0);
  // Every forgery is accounted for: rejected by the MAC, or dropped by the kernel's full queue.
  EXPECT_EQ(diagnostic("rx_bad_mac") + diagnostic("rx_kernel_dropped"), kFlood);
  EXPECT_EQ(diagnostic("rx_ok"), 2.0);
}

TEST_F(AuthenticatedLink, AGatewayWithAnotherKeyFailsActivationSayingSo) {
  parameters.set("startup_timeout_s", 0.3);
  ASSERT_TRUE(vehicle.configure(parameters, hardware_context()).is_ok());
  KeyedGateway& impostor = gateway;
  impostor.key = test_key(3);
  impostor.send_genuine(sample_sensor_packet(1, seconds_ns(1.0)));
  impostor.send_genuine(sample_sensor_packet(2, seconds_ns(1.2)));
  const runtime::Status status = vehicle.activate();
  ASSERT_FALSE(status.is_ok());
  EXPECT_EQ(status.message(),
            "hardware: no valid sensor packet from 127.0.0.1:" + std::to_string(gateway.port()) +
                " within 0.3 s (startup_timeout_s) on 127.0.0.1:" + std::to_string(driver_port) +
                "; received 0 ok, 0 malformed, 0 of the wrong size, 0 from other senders, 0 "
                "stale, 2 with a bad MAC (another key, or forged), 0 authentic but not "
                "answering this run's hello (is another core driving the gateway?)");
}

TEST_F(AuthenticatedLink, InsecureV1IsAnnouncedWithAWarning) {
  parameters.set("insecure", true);
  parameters.set("key_file", std::string(""));
  ::testing::internal::CaptureStderr();
  ASSERT_TRUE(vehicle.configure(parameters, hardware_context()).is_ok());
  EXPECT_EQ(::testing::internal::GetCapturedStderr(),
            "hardware: WARNING: insecure = true: wire protocol v1, packets are not "
            "authenticated; anyone who can reach this network can forge sensor data and "
            "commands\n");
}

}  // namespace
}  // namespace furrow::udp
