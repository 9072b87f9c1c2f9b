// Fuzz target: the vehicle side's decoder, v1 and v2 (the core's udp driver reads sensor packets).
#include <cstddef>
#include <cstdint>

#include "udp_reencode.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> input(data, size);
  furrow::fuzz::require_reencodes(furrow::udp::decode_sensor(input), input);
  furrow::fuzz::require_v2_reencodes<furrow::udp::SensorPacket>(
      [](auto datagram, const auto& key) { return furrow::udp::decode_sensor_v2(datagram, key); },
      input);
  return 0;
}
