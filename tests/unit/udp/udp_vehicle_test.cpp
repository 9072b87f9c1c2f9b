// The udp driver on loopback with wire protocol v1 (insecure = true): which packets it
// accepts, what it counts, what read() and write() return, and the exact messages of its
// setup errors. The authenticated v2 link is udp_link_authentication_test.cpp.
#include "furrow/udp/udp_vehicle.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <map>
#include <thread>

#include "udp_test_support.hpp"

namespace furrow::udp {
namespace {

using namespace testing;
namespace out = model::output;

class UdpDriver : public ::testing::Test {
 protected:
  void SetUp() override {
    driver_port = free_port();
    gateway.driver = {kLoopback, driver_port};
    parameters = driver_parameters(driver_port, gateway.port());
  }

  /// Configures, queues sensor packet 1 (t = 1 s), activates.
  void start() {
    const runtime::Status configured = vehicle.configure(parameters, hardware_context());
    ASSERT_TRUE(configured.is_ok()) << configured.message();
    gateway.send(sample_sensor_packet(1, seconds_ns(1.0)));
    const runtime::Status activated = vehicle.activate();
    ASSERT_TRUE(activated.is_ok()) << activated.message();
  }

  std::uint16_t driver_port = 0;
  Gateway gateway;
  runtime::ParameterSet parameters;
  UdpVehicle vehicle;
  runtime::Measurement measurement;
};

TEST_F(UdpDriver, DeliversTheFirstPacketAsTheMeasurementAfterActivation) {
  start();
  const runtime::TickStatus status = vehicle.read(0.0, measurement);
  EXPECT_EQ(status.code, runtime::TickCode::ok) << status.message;
  const SensorPacket sent = sample_sensor_packet(1, seconds_ns(1.0));
  for (int j = 0; j < model::kOutputSize; ++j) {
    EXPECT_EQ(measurement.values(j), sent.outputs[j]) << model::kOutputNames[j];
    EXPECT_TRUE(measurement.valid[j]) << model::kOutputNames[j];
  }
  EXPECT_EQ(vehicle.counters().rx_ok, 1u);
}

TEST_F(UdpDriver, ReturnsFromActivationHalfAPeriodAfterTheFirstPacket) {
  runtime::PluginContext context = hardware_context();
  context.period_s = 0.4;
  ASSERT_TRUE(vehicle.configure(parameters, context).is_ok());
  gateway.send(sample_sensor_packet(1, seconds_ns(1.0)));
  const auto begin = std::chrono::steady_clock::now();
  ASSERT_TRUE(vehicle.activate().is_ok());
  const double waited_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  // Ticks then fall midway between packets sent at the control rate. The upper bound only
  // catches a wait of the wrong size (a whole period or more).
  EXPECT_GE(waited_s, 0.19);
  EXPECT_LT(waited_s, 0.39);
  const std::vector<std::string> names = vehicle.diagnostic_names();
  std::vector<double> values(names.size());
  vehicle.diagnostics(values);
  EXPECT_GE(values[std::find(names.begin(), names.end(), "packet_age_s") - names.begin()], 0.19);
}

TEST_F(UdpDriver, KeepsOnlyTheNewestOfSeveralQueuedPackets) {
  start();
  SensorPacket newer = sample_sensor_packet(2, seconds_ns(1.2));
  newer.outputs[out::v] = 0.5;
  SensorPacket newest = sample_sensor_packet(3, seconds_ns(1.4));
  newest.outputs[out::v] = 0.75;
  gateway.send(newer);
  gateway.send(newest);
  settle();
  EXPECT_EQ(vehicle.read(0.0, measurement).code, runtime::TickCode::ok);
  EXPECT_EQ(measurement.values(out::v), 0.75);
  EXPECT_EQ(vehicle.counters().rx_ok, 3u);
}

TEST_F(UdpDriver, DropsAndCountsForeignDuplicateLateStaleTruncatedAndMalformedPackets) {
  start();  // Packet 1 at t = 1.0 s is the newest.
  UdpSocket stranger = open_loopback_socket();
  std::array<std::uint8_t, kMaxDatagramSize> bytes{};
  const std::size_t size = encode_into(sample_sensor_packet(2, seconds_ns(1.2)), bytes);
  ASSERT_TRUE(stranger.send_to(std::span<const std::uint8_t>(bytes.data(), size),
                               gateway.driver));           // foreign 1
  gateway.send(sample_sensor_packet(1, seconds_ns(1.0)));  // duplicate 1
  gateway.send(sample_sensor_packet(5, seconds_ns(1.8)));  // accepted: newest 5
  gateway.send(sample_sensor_packet(3, seconds_ns(1.4)));  // out of order 1
  gateway.send(sample_sensor_packet(3, seconds_ns(1.4)));  // duplicate 2
  gateway.send(sample_sensor_packet(1, seconds_ns(1.0)));  // replay: duplicate 3
  gateway.send(sample_sensor_packet(2, seconds_ns(1.2)));  // never seen, 0.6 s old: stale 1
  gateway.send(sample_sensor_packet(6, seconds_ns(1.2)));  // newer number, old time: stale 2
  gateway.send_bytes(std::span<const std::uint8_t>(bytes.data(), size - 1));  // truncated 1
  std::array<std::uint8_t, kMaxDatagramSize> corrupt = bytes;
  corrupt[40] ^= 0x04;
  gateway.send_bytes(std::span<const std::uint8_t>(corrupt.data(), size));  // bad CRC 1
  std::array<std::uint8_t, kMaxDatagramSize> command{};
  const std::size_t command_size = encode_into(sample_command_packet(), command);
  gateway.send_bytes(std::span<const std::uint8_t>(command.data(), command_size));  // malformed 1
  settle();

  EXPECT_EQ(vehicle.read(0.2, measurement).code, runtime::TickCode::ok);
  const LinkCounters& counters = vehicle.counters();
  EXPECT_EQ(counters.rx_ok, 2u);
  EXPECT_EQ(counters.rx_foreign, 1u);
  EXPECT_EQ(counters.rx_duplicate, 3u);
  EXPECT_EQ(counters.rx_out_of_order, 1u);
  EXPECT_EQ(counters.rx_stale, 2u);
  EXPECT_EQ(counters.rx_malformed, 1u);
  EXPECT_EQ(counters.rx_truncated, 1u);
  EXPECT_EQ(counters.rx_bad_crc, 1u);
  EXPECT_EQ(counters.last_reject, CodecStatus::wrong_type);

  const std::vector<std::string> names = vehicle.diagnostic_names();
  std::vector<double> values(names.size());
  vehicle.diagnostics(values);
  const std::map<std::string, double> expected = {
      {"rx_ok", 2},
      {"rx_malformed", 1},
      {"rx_truncated", 1},
      {"rx_bad_crc", 1},
      {"rx_foreign", 1},
      {"rx_duplicate", 3},
      {"rx_stale", 2},
      {"rx_out_of_order", 1},
      {"sensor_sequence", 5},
      // The command packet came last: an intact packet of the other type.
      {"rx_last_reject", static_cast<double>(CodecStatus::wrong_type)}};
  for (std::size_t j = 0; j < names.size(); ++j) {
    if (const auto found = expected.find(names[j]); found != expected.end()) {
      EXPECT_EQ(values[j], found->second) << names[j];
    }
  }
  // packet_age_s: packet 5 arrived a settle() ago, well within stale_after_s.
  const double age_s =
      values[std::find(names.begin(), names.end(), "packet_age_s") - names.begin()];
  EXPECT_EQ(age_s >= 0.0 && age_s < 0.5, true) << "packet_age_s " << age_s;
}

TEST_F(UdpDriver, IsDegradedWithoutANewPacketAndFailsOnceTheNewestIsStale) {
  parameters.set("stale_after_s", 0.15);
  start();
  EXPECT_EQ(vehicle.read(0.0, measurement).code, runtime::TickCode::ok);
  const runtime::TickStatus again = vehicle.read(0.2, measurement);
  EXPECT_EQ(again.code, runtime::TickCode::degraded);
  EXPECT_EQ(again.message, "no new sensor packet since the last tick");
  for (int j = 0; j < model::kOutputSize; ++j) EXPECT_FALSE(measurement.valid[j]);
  std::this_thread::sleep_for(std::chrono::milliseconds(250));
  const runtime::TickStatus stale = vehicle.read(0.4, measurement);
  EXPECT_EQ(stale.code, runtime::TickCode::failed);
  EXPECT_EQ(stale.message, "sensor data stale: no packet within stale_after_s");
  gateway.send(sample_sensor_packet(2, seconds_ns(1.4)));
  settle();
  EXPECT_EQ(vehicle.read(0.6, measurement).code, runtime::TickCode::ok);
}

TEST_F(UdpDriver, ClearsTheAntennaPositionsOfAReceiverWithoutAGoodEnoughFix) {
  start();
  SensorPacket packet = sample_sensor_packet(2, seconds_ns(1.2));
  packet.tractor_fix = FixQuality::none;
  packet.trailer_fix = FixQuality::float_rtk;
  gateway.send(packet);
  settle();
  ASSERT_EQ(vehicle.read(0.2, measurement).code, runtime::TickCode::ok);
  EXPECT_FALSE(measurement.valid[out::xt]);
  EXPECT_FALSE(measurement.valid[out::yt]);
  EXPECT_FALSE(measurement.valid[out::xi]);  // float < the default minimum "fixed"
  EXPECT_FALSE(measurement.valid[out::yi]);
  EXPECT_TRUE(measurement.valid[out::v]);
  EXPECT_TRUE(measurement.valid[out::beta]);
  EXPECT_FALSE(measurement.gnss_valid());
}

TEST_F(UdpDriver, AcceptsAFloatFixWhenTheMinimumIsFloat) {
  parameters.set("minimum_fix", std::string("float"));
  start();
  SensorPacket packet = sample_sensor_packet(2, seconds_ns(1.2));
  packet.trailer_fix = FixQuality::float_rtk;
  packet.valid_bits = kValidBitsMask & ~(1u << out::hp);
  gateway.send(packet);
  settle();
  ASSERT_EQ(vehicle.read(0.2, measurement).code, runtime::TickCode::ok);
  EXPECT_TRUE(measurement.gnss_valid());
  EXPECT_FALSE(measurement.valid[out::hp]);
}

TEST_F(UdpDriver, SendsTheCommandWithTheSequenceOfTheSensorPacketItWasComputedFrom) {
  start();
  ASSERT_EQ(vehicle.read(0.0, measurement).code, runtime::TickCode::ok);
  runtime::Command command;
  command.input << 0.1, -0.05, 55.0;
  ASSERT_EQ(vehicle.write(command).code, runtime::TickCode::ok);
  Decoded<CommandPacket> received = gateway.receive_command();
  ASSERT_TRUE(received.ok()) << received.message;
  EXPECT_EQ(received.packet.delta_t_rad, 0.1);
  EXPECT_EQ(received.packet.delta_i_rad, -0.05);
  EXPECT_EQ(received.packet.hp_pct, 55.0);
  EXPECT_EQ(received.packet.mode, WireCommandMode::run);
  EXPECT_EQ(received.packet.sensor_sequence_echo, 1u);
  const std::uint32_t first_sequence = received.packet.sequence;

  gateway.send(sample_sensor_packet(9, seconds_ns(1.2)));
  settle();
  ASSERT_EQ(vehicle.read(0.2, measurement).code, runtime::TickCode::ok);
  ASSERT_EQ(vehicle.write(command).code, runtime::TickCode::ok);
  received = gateway.receive_command();
  ASSERT_TRUE(received.ok());
  EXPECT_EQ(received.packet.sequence, first_sequence + 1);
  EXPECT_EQ(received.packet.sensor_sequence_echo, 9u);
  EXPECT_EQ(vehicle.counters().tx_ok, 2u);
}

TEST_F(UdpDriver, RefusesANonFiniteCommandWithoutSendingIt) {
  start();
  runtime::Command command;
  command.input << 0.1, std::nan(""), 55.0;
  const runtime::TickStatus status = vehicle.write(command);
  EXPECT_EQ(status.code, runtime::TickCode::failed);
  EXPECT_EQ(status.message, "non-finite command");
  EXPECT_FALSE(gateway.socket.wait_readable(0.05));
  EXPECT_EQ(vehicle.counters().tx_ok, 0u);
}

TEST_F(UdpDriver, SendsASafeStopHoldingTheSteeringOnDeactivate) {
  start();
  runtime::Command command;
  command.input << 0.2, -0.1, 70.0;
  ASSERT_EQ(vehicle.write(command).code, runtime::TickCode::ok);
  ASSERT_TRUE(gateway.receive_command().ok());
  vehicle.deactivate();
  const Decoded<CommandPacket> stop = gateway.receive_command();
  ASSERT_TRUE(stop.ok()) << stop.message;
  EXPECT_EQ(stop.packet.mode, WireCommandMode::safe_stop);
  EXPECT_EQ(stop.packet.delta_t_rad, 0.2);
  EXPECT_EQ(stop.packet.delta_i_rad, -0.1);
  EXPECT_EQ(stop.packet.hp_pct, 0.0);
}

TEST_F(UdpDriver, FailsActivationWhenNoValidPacketArrivesAndSaysWhatItGot) {
  parameters.set("startup_timeout_s", 0.2);
  ASSERT_TRUE(vehicle.configure(parameters, hardware_context()).is_ok());
  std::array<std::uint8_t, 8> junk{1, 2, 3, 4, 5, 6, 7, 8};
  gateway.send_bytes(junk);
  const auto begin = std::chrono::steady_clock::now();
  const runtime::Status status = vehicle.activate();
  const double waited_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  ASSERT_FALSE(status.is_ok());
  EXPECT_EQ(status.message(),
            "hardware: no valid sensor packet from 127.0.0.1:" + std::to_string(gateway.port()) +
                " within 0.2 s (startup_timeout_s) on 127.0.0.1:" + std::to_string(driver_port) +
                "; received 0 ok, 1 malformed, 0 of the wrong size, 0 from other senders, 0 "
                "stale, 0 with a bad CRC");
  // It waits the whole timeout, not much longer (the bound only guards against a hang).
  EXPECT_GE(waited_s, 0.19);
  EXPECT_LT(waited_s, 5.0);
}

TEST_F(UdpDriver, NamesTheKeyAndTheTextOfABadAddress) {
  parameters.set("peer_address", std::string("300.1.2.3"));
  parameters.set("bind_address", std::string("localhost"));
  const runtime::Status status = vehicle.configure(parameters, hardware_context());
  ASSERT_FALSE(status.is_ok());
  EXPECT_EQ(status.message(),
            "hardware.bind_address: 'localhost' is not an IPv4 address\n"
            "hardware.peer_address: '300.1.2.3' is not an IPv4 address");
}

TEST_F(UdpDriver, NamesThePortAndTheSystemErrorWhenThePortIsTaken) {
  SocketOpenResult holder = UdpSocket::open({kLoopback, driver_port});
  ASSERT_TRUE(holder.socket) << holder.error;
  const runtime::Status status = vehicle.configure(parameters, hardware_context());
  ASSERT_FALSE(status.is_ok());
  EXPECT_EQ(status.message(), "hardware.bind_port: cannot bind 127.0.0.1:" +
                                  std::to_string(driver_port) + ": Address already in use");
}

TEST_F(UdpDriver, ReadAndWriteFailBeforeConfigure) {
  EXPECT_EQ(vehicle.read(0.0, measurement).message, "udp not configured");
  EXPECT_EQ(vehicle.write(runtime::Command{}).message, "udp not configured");
  EXPECT_FALSE(vehicle.activate().is_ok());
}

}  // namespace
}  // namespace furrow::udp
