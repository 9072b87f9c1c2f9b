#pragma once
// The property both packet decoders' fuzz targets check, for wire protocol v1 and v2: a
// datagram either fails to decode with a message, or decodes to a packet that encodes back to
// exactly the same bytes. For v2 the input is decoded as it came and once more with its last
// kMacSize bytes replaced by the MAC of the rest under a fixed key, so that the fuzzer reaches the
// header and payload checks behind the MAC.

#include <sodium.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <span>

#include "furrow/udp/authenticated_codec.hpp"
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

/// The v2 seed packets are signed with this key: bytes 0, 1, ..., 31.
inline const udp::LinkKey& fuzz_link_key() {
  static const udp::LinkKey key([] {
    std::array<std::uint8_t, udp::kLinkKeySize> bytes{};
    for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<std::uint8_t>(i);
    return bytes;
  }());
  return key;
}

template <class Packet>
void require_v2_reencodes(const udp::Decoded<Packet>& decoded,
                          std::span<const std::uint8_t> datagram) {
  if (!decoded.ok()) {
    require(!decoded.message.empty());
    return;
  }
  std::array<std::uint8_t, udp::kMaxDatagramSize> buffer{};
  const udp::Encoded encoded = udp::encode_v2(decoded.packet, fuzz_link_key(), buffer);
  require(encoded.ok());
  require(encoded.size == datagram.size());
  require(std::memcmp(buffer.data(), datagram.data(), datagram.size()) == 0);
}

/// `decode_v2` is decode_sensor_v2 or decode_command_v2.
template <class Packet, class DecodeV2>
void require_v2_reencodes(DecodeV2 decode_v2, std::span<const std::uint8_t> input) {
  const udp::LinkKey& key = fuzz_link_key();
  require_v2_reencodes<Packet>(decode_v2(input, key), input);
  if (input.size() < udp::kMacSize || input.size() > udp::kMaxDatagramSize) return;
  std::array<std::uint8_t, udp::kMaxDatagramSize> signed_input{};
  std::memcpy(signed_input.data(), input.data(), input.size());
  const std::size_t covered = input.size() - udp::kMacSize;
  crypto_auth(signed_input.data() + covered, signed_input.data(), covered, key.data());
  const std::span<const std::uint8_t> datagram(signed_input.data(), input.size());
  require_v2_reencodes<Packet>(decode_v2(datagram, key), datagram);
}

}  // namespace furrow::fuzz
