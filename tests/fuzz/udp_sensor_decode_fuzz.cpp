// Fuzz target: the vehicle side's decoder (the core's udp driver reads sensor packets).
#include <cstddef>
#include <cstdint>

#include "udp_reencode.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> input(data, size);
  furrow::fuzz::require_reencodes(furrow::udp::decode_sensor(input), input);
  return 0;
}
