#pragma once
// Encoding and decoding of wire packets, protocol version 1 (unauthenticated, selected only by
// `insecure = true`; version 2 is authenticated_codec.hpp). Neither allocates nor throws;
// decoding accepts any byte sequence, reads only inside it, and says exactly what is wrong
// with a bad one.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "furrow/udp/wire_protocol.hpp"

namespace furrow::udp {

/// The numbers are fixed: logs show them (the udp driver's rx_last_reject column).
enum class CodecStatus : std::uint8_t {
  ok = 0,
  too_short = 1,            ///< Fewer bytes than a header and a CRC.
  bad_magic = 2,            ///< Not a Furrow packet.
  unsupported_version = 3,  ///< Another protocol version.
  unknown_type = 4,         ///< Packet type neither sensor nor command.
  wrong_type = 5,           ///< A valid packet of the other type.
  bad_length = 6,           ///< Payload length field or datagram size does not fit the type.
  bad_crc = 7,              ///< Trailer does not match header + payload.
  non_finite_value = 8,     ///< NaN or infinity where a number is required.
  bad_field = 9,            ///< Out-of-range enum, reserved bits or bytes set.
  buffer_too_small = 10,    ///< Encoding only: the output buffer cannot hold the packet.
  bad_mac = 11,             ///< v2: the MAC does not match (forged, tampered, another key).
};

inline constexpr std::size_t kCodecStatusCount = 12;

std::string_view codec_status_name(CodecStatus status) noexcept;

template <class Packet>
struct Decoded {
  CodecStatus status = CodecStatus::ok;
  std::string_view message{};  ///< A string literal; empty when ok.
  Packet packet{};             ///< Meaningful only when ok.

  bool ok() const noexcept { return status == CodecStatus::ok; }
};

struct Encoded {
  CodecStatus status = CodecStatus::ok;
  std::string_view message{};  ///< A string literal; empty when ok.
  std::size_t size = 0;        ///< Bytes written when ok.

  bool ok() const noexcept { return status == CodecStatus::ok; }
};

/// Values whose valid bit is set must be finite; others are sent as they are.
Encoded encode(const SensorPacket& packet, std::span<std::uint8_t> buffer) noexcept;
/// All values must be finite.
Encoded encode(const CommandPacket& packet, std::span<std::uint8_t> buffer) noexcept;

Decoded<SensorPacket> decode_sensor(std::span<const std::uint8_t> datagram) noexcept;
Decoded<CommandPacket> decode_command(std::span<const std::uint8_t> datagram) noexcept;

}  // namespace furrow::udp
