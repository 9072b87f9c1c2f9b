#pragma once
// The codec of the version a link runs: v2 with its key, v1 when insecure. The receivers and
// senders call these so that neither has a second copy of the choice.

#include <cstddef>
#include <span>

#include "furrow/udp/authenticated_codec.hpp"
#include "furrow/udp/codec.hpp"
#include "furrow/udp/link_security.hpp"

namespace furrow::udp {

template <class Packet>
Encoded encode_for(const LinkSecurity& security, const Packet& packet,
                   std::span<std::uint8_t> buffer) noexcept {
  return security.key ? encode_v2(packet, *security.key, buffer) : encode(packet, buffer);
}

inline Decoded<SensorPacket> decode_sensor_for(const LinkSecurity& security,
                                               std::span<const std::uint8_t> datagram) noexcept {
  return security.key ? decode_sensor_v2(datagram, *security.key) : decode_sensor(datagram);
}

inline Decoded<CommandPacket> decode_command_for(const LinkSecurity& security,
                                                 std::span<const std::uint8_t> datagram) noexcept {
  return security.key ? decode_command_v2(datagram, *security.key) : decode_command(datagram);
}

inline std::size_t sensor_packet_size(const LinkSecurity& security) noexcept {
  return security.key ? kSensorPacketSizeV2 : kSensorPacketSize;
}

inline std::size_t command_packet_size(const LinkSecurity& security) noexcept {
  return security.key ? kCommandPacketSizeV2 : kCommandPacketSize;
}

}  // namespace furrow::udp
