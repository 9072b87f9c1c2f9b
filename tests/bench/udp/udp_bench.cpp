// Cost of the wire codecs (v1: encode and decode, CRC-32; v2: encode with its MAC, verify and
// decode) and of one driver read() over loopback: v1, v2, and v2 with a flood of forgeries
// queued in front of the real packet.
#include <benchmark/benchmark.h>
#include <fcntl.h>
#include <unistd.h>

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "furrow/udp/authenticated_codec.hpp"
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

LinkKey bench_key(std::uint8_t salt = 0) {
  std::array<std::uint8_t, kLinkKeySize> bytes{};
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<std::uint8_t>(i + salt);
  return LinkKey(bytes);
}

void BM_EncodeAndMacSensorPacketV2(benchmark::State& state) {
  const SensorPacket packet = sensor_packet();
  const LinkKey key = bench_key();
  std::array<std::uint8_t, kSensorPacketSizeV2> bytes{};
  for (auto _ : state) {
    benchmark::DoNotOptimize(encode_v2(packet, key, bytes));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_EncodeAndMacSensorPacketV2);

void BM_VerifyAndDecodeSensorPacketV2(benchmark::State& state) {
  const LinkKey key = bench_key();
  std::array<std::uint8_t, kSensorPacketSizeV2> bytes{};
  (void)encode_v2(sensor_packet(), key, bytes);
  for (auto _ : state) {
    benchmark::DoNotOptimize(bytes.data());
    benchmark::DoNotOptimize(decode_sensor_v2(bytes, key));
  }
}
BENCHMARK(BM_VerifyAndDecodeSensorPacketV2);

/// A forgery costs the receiver the MAC check and nothing more.
void BM_RejectForgedSensorPacketV2(benchmark::State& state) {
  std::array<std::uint8_t, kSensorPacketSizeV2> bytes{};
  (void)encode_v2(sensor_packet(), bench_key(9), bytes);
  const LinkKey key = bench_key();
  for (auto _ : state) {
    benchmark::DoNotOptimize(bytes.data());
    benchmark::DoNotOptimize(decode_sensor_v2(bytes, key));
  }
}
BENCHMARK(BM_RejectForgedSensorPacketV2);

void BM_EncodeAndMacCommandPacketV2(benchmark::State& state) {
  CommandPacket packet;
  packet.delta_t_rad = 0.1;
  packet.hp_pct = 50.0;
  const LinkKey key = bench_key();
  std::array<std::uint8_t, kCommandPacketSizeV2> bytes{};
  for (auto _ : state) {
    benchmark::DoNotOptimize(encode_v2(packet, key, bytes));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_EncodeAndMacCommandPacketV2);

void BM_VerifyAndDecodeCommandPacketV2(benchmark::State& state) {
  CommandPacket packet;
  packet.delta_t_rad = 0.1;
  packet.hp_pct = 50.0;
  const LinkKey key = bench_key();
  std::array<std::uint8_t, kCommandPacketSizeV2> bytes{};
  (void)encode_v2(packet, key, bytes);
  for (auto _ : state) {
    benchmark::DoNotOptimize(bytes.data());
    benchmark::DoNotOptimize(decode_command_v2(bytes, key));
  }
}
BENCHMARK(BM_VerifyAndDecodeCommandPacketV2);

/// A driver on loopback with wire protocol v2, activated by a gateway that answered its hello.
struct KeyedBench {
  LinkKey key = bench_key();
  std::string key_file = (std::filesystem::temp_directory_path() /
                          ("furrow-udp-bench-" + std::to_string(::getpid()) + ".key"))
                             .string();
  std::optional<UdpSocket> gateway = std::move(UdpSocket::open({0x7F000001, 0}).socket);
  Ipv4Endpoint driver{0x7F000001, 0};
  UdpVehicle vehicle;
  SensorPacket packet = sensor_packet();
  std::uint64_t core_session = 0;
  std::array<std::uint8_t, kSensorPacketSizeV2> bytes{};

  bool start() {
    ::unlink(key_file.c_str());
    const int descriptor = ::open(key_file.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0600);
    const bool written = ::write(descriptor, key.data(), kLinkKeySize) == kLinkKeySize;
    ::close(descriptor);
    SocketOpenResult probe = UdpSocket::open({0x7F000001, 0});
    driver.port = probe.socket->local_endpoint().port;
    probe.socket.reset();
    runtime::ParameterSet parameters;
    parameters.set("bind_address", std::string("127.0.0.1"));
    parameters.set("bind_port", std::int64_t{driver.port});
    parameters.set("peer_port", std::int64_t{gateway->local_endpoint().port});
    parameters.set("key_file", key_file);
    runtime::PluginContext context;
    context.instance_name = "hardware";
    const bool configured = written && vehicle.configure(parameters, context).is_ok();
    ::unlink(key_file.c_str());
    if (!configured) return false;
    std::thread responder([&] { answer_hello(); });
    const bool activated = vehicle.activate().is_ok();
    responder.join();
    return activated;
  }
  void answer_hello() {
    std::array<std::uint8_t, kMaxDatagramSize> buffer{};
    Datagram datagram;
    if (!gateway->wait_readable(1.0)) return;
    if (gateway->receive(buffer, datagram) != ReceiveOutcome::datagram) return;
    core_session =
        decode_command_v2(std::span<const std::uint8_t>(buffer.data(), datagram.size), key)
            .packet.session;
    send_next(key);
  }
  void send_next(const LinkKey& with) {
    ++packet.sequence;
    packet.timestamp_ns += 200'000'000;
    packet.session = 77;
    packet.peer_session = core_session;
    (void)encode_v2(packet, with, bytes);
    (void)gateway->send_to(bytes, driver);
  }
};

/// One tick's read() over v2: the packet is sent (untimed), read() drains, verifies, decodes.
void BM_DriverReadOfOnePacketOverLoopbackV2(benchmark::State& state) {
  KeyedBench bench;
  if (!bench.start()) {
    state.SkipWithError("configure or activate failed");
    return;
  }
  runtime::Measurement measurement;
  for (auto _ : state) {
    state.PauseTiming();
    bench.send_next(bench.key);
    state.ResumeTiming();
    benchmark::DoNotOptimize(bench.vehicle.read(0.0, measurement));
  }
}
BENCHMARK(BM_DriverReadOfOnePacketOverLoopbackV2)->Unit(benchmark::kMicrosecond);

/// The tick's read() when a flood queued N forgeries before the real packet: the latency a
/// flood adds to one tick (read() drains at most 4096 datagrams per call).
void BM_DriverReadBehindAFloodOfForgeriesV2(benchmark::State& state) {
  KeyedBench bench;
  if (!bench.start()) {
    state.SkipWithError("configure or activate failed");
    return;
  }
  const LinkKey forger = bench_key(5);
  runtime::Measurement measurement;
  for (auto _ : state) {
    state.PauseTiming();
    for (int k = 0; k < state.range(0); ++k) bench.send_next(forger);
    bench.send_next(bench.key);
    state.ResumeTiming();
    benchmark::DoNotOptimize(bench.vehicle.read(0.0, measurement));
  }
  state.counters["forgeries_rejected"] = static_cast<double>(bench.vehicle.counters().rx_bad_mac);
}
BENCHMARK(BM_DriverReadBehindAFloodOfForgeriesV2)
    ->Arg(100)
    ->Arg(200)
    ->Unit(benchmark::kMicrosecond);

/// One tick's read(): the gateway's packet is sent (untimed), then read() drains and decodes it.
void BM_DriverReadOfOnePacketOverLoopbackV1(benchmark::State& state) {
  SocketOpenResult gateway = UdpSocket::open({0x7F000001, 0});
  SocketOpenResult probe = UdpSocket::open({0x7F000001, 0});
  const std::uint16_t driver_port = probe.socket->local_endpoint().port;
  probe.socket.reset();
  runtime::ParameterSet parameters;
  parameters.set("bind_address", std::string("127.0.0.1"));
  parameters.set("bind_port", std::int64_t{driver_port});
  parameters.set("peer_port", std::int64_t{gateway.socket->local_endpoint().port});
  parameters.set("insecure", true);  // v1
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
BENCHMARK(BM_DriverReadOfOnePacketOverLoopbackV1)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace furrow::udp

BENCHMARK_MAIN();
