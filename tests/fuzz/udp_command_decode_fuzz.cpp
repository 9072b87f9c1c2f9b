// Fuzz target: the gateway side's decoder (the vehicle emulator reads command packets).
#include <cstddef>
#include <cstdint>

#include "udp_reencode.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> input(data, size);
  furrow::fuzz::require_reencodes(furrow::udp::decode_command(input), input);
  return 0;
}
