#pragma once
// What both protocol versions share: the header's common fields, the order of the checks a
// decoder makes, and the two payloads. A version differs only in its header size and its
// trailer (CRC-32 for v1, MAC for v2), described by a Framing.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "furrow/udp/codec.hpp"

namespace furrow::udp::wire {

/// How one protocol version frames a payload.
struct Framing {
  std::uint16_t version;
  std::size_t header_size;
  std::size_t trailer_size;
  std::string_view too_short_message;
  std::string_view wrong_version_message;
  CodecStatus trailer_failure;  ///< bad_crc or bad_mac.
  std::string_view trailer_failure_message;
  /// True when `trailer` matches `covered` (header and payload).
  bool (*trailer_matches)(std::span<const std::uint8_t> covered, const std::uint8_t* trailer,
                          const void* context) noexcept;
  const void* context;  ///< The key, for v2.
};

struct FrameCheck {
  CodecStatus status = CodecStatus::ok;
  std::string_view message{};
  std::uint32_t sequence = 0;
  std::uint64_t timestamp_ns = 0;
};

std::size_t payload_size_of(PacketType type) noexcept;

/// Magic, version, type, sequence, timestamp and payload length (the first 24 bytes).
void write_common_header(std::uint8_t* at, std::uint16_t version, PacketType type,
                         std::uint32_t sequence, std::uint64_t timestamp_ns) noexcept;

/// In a fixed order: size, magic, version, type, lengths, trailer, then whether the type is
/// the one expected. Reads only inside `datagram`.
FrameCheck check_frame(std::span<const std::uint8_t> datagram, PacketType expected,
                       const Framing& framing) noexcept;

/// Encoding refuses what decoding would refuse.
Encoded check_encodable(const SensorPacket& packet) noexcept;
Encoded check_encodable(const CommandPacket& packet, WireCommandMode highest_mode) noexcept;

void write_payload(const SensorPacket& packet, std::uint8_t* payload) noexcept;
void write_payload(const CommandPacket& packet, std::uint8_t* payload) noexcept;

/// Fills the payload's fields of `packet`; bad_field / non_finite_value on a bad one.
FrameCheck read_payload(const std::uint8_t* payload, SensorPacket& packet) noexcept;
FrameCheck read_payload(const std::uint8_t* payload, WireCommandMode highest_mode,
                        CommandPacket& packet) noexcept;

}  // namespace furrow::udp::wire
