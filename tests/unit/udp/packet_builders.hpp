#pragma once
// Well-formed packets for the udp tests, and a helper that re-signs bytes after a test edits
// them (so a test can reach the checks that come after the CRC).

#include <array>
#include <cstdint>
#include <span>

#include "furrow/udp/authenticated_codec.hpp"
#include "furrow/udp/codec.hpp"
#include "furrow/udp/crc32.hpp"

namespace furrow::udp::testing {

inline SensorPacket sample_sensor_packet(std::uint32_t sequence = 7,
                                         std::uint64_t timestamp_ns = 1'000'000'000) {
  SensorPacket packet;
  packet.sequence = sequence;
  packet.timestamp_ns = timestamp_ns;
  const double values[model::kOutputSize] = {12.5, -3.25, 10.125, -3.5, 0.98,
                                             0.05, -0.02, 61.0,   0.1};
  for (int j = 0; j < model::kOutputSize; ++j) packet.outputs[j] = values[j];
  packet.tractor_fix = FixQuality::fixed_rtk;
  packet.trailer_fix = FixQuality::fixed_rtk;
  packet.valid_bits = kValidBitsMask;
  return packet;
}

inline CommandPacket sample_command_packet(std::uint32_t sequence = 3) {
  CommandPacket packet;
  packet.sequence = sequence;
  packet.timestamp_ns = 2'000'000'000;
  packet.delta_t_rad = 0.125;
  packet.delta_i_rad = -0.0625;
  packet.hp_pct = 62.5;
  packet.mode = WireCommandMode::run;
  packet.sensor_sequence_echo = 41;
  return packet;
}

/// A fixed link key: byte i is i + salt (salt 0: bytes 0, 1, ..., 31).
inline LinkKey test_key(std::uint8_t salt = 0) {
  std::array<std::uint8_t, kLinkKeySize> bytes{};
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<std::uint8_t>(i + salt);
  return LinkKey(bytes);
}

template <class Packet, std::size_t N>
std::size_t encode_into(const Packet& packet, std::array<std::uint8_t, N>& buffer) {
  const Encoded encoded = encode(packet, buffer);
  return encoded.ok() ? encoded.size : 0;
}

/// Rewrites the CRC trailer of a packet of `size` bytes after its content was edited.
inline void resign(std::span<std::uint8_t> bytes) {
  const std::size_t body = bytes.size() - kCrcSize;
  const std::uint32_t crc = crc32(bytes.first(body));
  for (int i = 0; i < 4; ++i) bytes[body + i] = static_cast<std::uint8_t>(crc >> (8 * i));
}

}  // namespace furrow::udp::testing
