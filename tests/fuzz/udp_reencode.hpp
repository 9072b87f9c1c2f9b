#pragma once
// The property both packet decoders' fuzz targets check: a datagram either fails to decode
// with a message, or decodes to a packet that encodes back to exactly the same bytes.

#include <array>
#include <cstdint>
#include <cstring>
#include <span>

#include "furrow/udp/codec.hpp"
#include "fuzz_input_file.hpp"

namespace furrow::fuzz {

template <class Packet>
void require_reencodes(const udp::Decoded<Packet>& decoded, std::span<const std::uint8_t> input) {
  if (!decoded.ok()) {
    require(!decoded.message.empty());
    return;
  }
  std::array<std::uint8_t, udp::kMaxDatagramSize> buffer{};
  const udp::Encoded encoded = udp::encode(decoded.packet, buffer);
  require(encoded.ok());
  require(encoded.size == input.size());
  require(std::memcmp(buffer.data(), input.data(), input.size()) == 0);
}

}  // namespace furrow::fuzz
