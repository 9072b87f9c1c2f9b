// Cost of the wire codec (encode and decode of each packet type, CRC-32 of a sensor packet)
// and of one driver read() that drains one sensor packet from a loopback socket.
#include <benchmark/benchmark.h>

#include <array>

#include "furrow/udp/codec.hpp"
#include "furrow/udp/crc32.hpp"
#include "furrow/udp/udp_vehicle.hpp"

namespace furrow::udp {
namespace {

SensorPacket sensor_packet() {
  SensorPacket packet;
  packet.sequence = 7;
  packet.timestamp_ns = 1'000'000'000;
  for (int j = 0; j < model::kOutputSize; ++j) packet.outputs[j] = 0.1 * (j + 1);
  packet.tractor_fix = FixQuality::fixed_rtk;
  packet.trailer_fix = FixQuality::fixed_rtk;
  packet.valid_bits = kValidBitsMask;
  return packet;
}

void BM_Crc32OfASensorPacket(benchmark::State& state) {
  std::array<std::uint8_t, kSensorPacketSize - kCrcSize> bytes{};
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<std::uint8_t>(i);
  for (auto _ : state) {
    benchmark::DoNotOptimize(bytes.data());
    benchmark::DoNotOptimize(crc32(bytes));
  }
}
BENCHMARK(BM_Crc32OfASensorPacket);

void BM_EncodeSensorPacket(benchmark::State& state) {
  const SensorPacket packet = sensor_packet();
  std::array<std::uint8_t, kSensorPacketSize> bytes{};
  for (auto _ : state) {
    benchmark::DoNotOptimize(encode(packet, bytes));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_EncodeSensorPacket);

void BM_DecodeSensorPacket(benchmark::State& state) {
  std::array<std::uint8_t, kSensorPacketSize> bytes{};
  (void)encode(sensor_packet(), bytes);
  for (auto _ : state) {
    benchmark::DoNotOptimize(bytes.data());
    benchmark::DoNotOptimize(decode_sensor(bytes));
  }
}
BENCHMARK(BM_DecodeSensorPacket);

void BM_DecodeCommandPacket(benchmark::State& state) {
  CommandPacket packet;
  packet.delta_t_rad = 0.1;
  packet.hp_pct = 50.0;
  std::array<std::uint8_t, kCommandPacketSize> bytes{};
  (void)encode(packet, bytes);
  for (auto _ : state) {
    benchmark::DoNotOptimize(bytes.data());
    benchmark::DoNotOptimize(decode_command(bytes));
  }
}
BENCHMARK(BM_DecodeCommandPacket);

/// One tick's read(): the gateway's packet is sent (untimed), then read() drains and decodes it.
void BM_DriverReadOfOnePacketOverLoopback(benchmark::State& state) {
  SocketOpenResult gateway = UdpSocket::open({0x7F000001, 0});
  SocketOpenResult probe = UdpSocket::open({0x7F000001, 0});
  const std::uint16_t driver_port = probe.socket->local_endpoint().port;
  probe.socket.reset();
  runtime::ParameterSet parameters;
  parameters.set("bind_address", std::string("127.0.0.1"));
  parameters.set("bind_port", std::int64_t{driver_port});
  parameters.set("peer_port", std::int64_t{gateway.socket->local_endpoint().port});
  runtime::PluginContext context;
  context.instance_name = "hardware";
  UdpVehicle vehicle;
  if (!vehicle.configure(parameters, context)) {
    state.SkipWithError("configure failed");
    return;
  }
  SensorPacket packet = sensor_packet();
  std::array<std::uint8_t, kSensorPacketSize> bytes{};
  const Ipv4Endpoint driver{0x7F000001, driver_port};
  (void)encode(packet, bytes);
  (void)gateway.socket->send_to(bytes, driver);
  if (!vehicle.activate()) {
    state.SkipWithError("activate failed");
    return;
  }
  runtime::Measurement measurement;
  for (auto _ : state) {
    state.PauseTiming();
    ++packet.sequence;
    packet.timestamp_ns += 200'000'000;
    (void)encode(packet, bytes);
    (void)gateway.socket->send_to(bytes, driver);
    state.ResumeTiming();
    benchmark::DoNotOptimize(vehicle.read(0.0, measurement));
  }
}
BENCHMARK(BM_DriverReadOfOnePacketOverLoopback)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace furrow::udp

BENCHMARK_MAIN();
