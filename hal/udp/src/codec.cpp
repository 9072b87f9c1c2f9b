#include "furrow/udp/codec.hpp"

#include "byte_order.hpp"
#include "furrow/udp/crc32.hpp"
#include "packet_layout.hpp"

namespace furrow::udp {

namespace {

bool crc_matches(std::span<const std::uint8_t> covered, const std::uint8_t* trailer,
                 const void*) noexcept {
  return crc32(covered) == wire::get_u32(trailer);
}

constexpr wire::Framing kFramingV1{kProtocolVersion,
                                   kHeaderSize,
                                   kCrcSize,
                                   "datagram shorter than a header and a CRC",
                                   "protocol version is not 1",
                                   CodecStatus::bad_crc,
                                   "CRC-32 does not match header and payload",
                                   &crc_matches,
                                   nullptr};

template <class Packet>
Encoded encode_v1(const Packet& packet, PacketType type, std::span<std::uint8_t> buffer) noexcept {
  std::uint8_t* bytes = buffer.data();
  wire::write_common_header(bytes, kProtocolVersion, type, packet.sequence, packet.timestamp_ns);
  wire::write_payload(packet, bytes + kHeaderSize);
  const std::size_t covered = kHeaderSize + wire::payload_size_of(type);
  wire::put_u32(bytes + covered, crc32(std::span<const std::uint8_t>(bytes, covered)));
  return {CodecStatus::ok, {}, covered + kCrcSize};
}

template <class Packet>
void take_header(const wire::FrameCheck& frame, Decoded<Packet>& result) noexcept {
  result.status = frame.status;
  result.message = frame.message;
  result.packet.sequence = frame.sequence;
  result.packet.timestamp_ns = frame.timestamp_ns;
}

}  // namespace

std::string_view codec_status_name(CodecStatus status) noexcept {
  switch (status) {
    case CodecStatus::ok:
      return "ok";
    case CodecStatus::too_short:
      return "too_short";
    case CodecStatus::bad_magic:
      return "bad_magic";
    case CodecStatus::unsupported_version:
      return "unsupported_version";
    case CodecStatus::unknown_type:
      return "unknown_type";
    case CodecStatus::wrong_type:
      return "wrong_type";
    case CodecStatus::bad_length:
      return "bad_length";
    case CodecStatus::bad_crc:
      return "bad_crc";
    case CodecStatus::non_finite_value:
      return "non_finite_value";
    case CodecStatus::bad_field:
      return "bad_field";
    case CodecStatus::buffer_too_small:
      return "buffer_too_small";
    case CodecStatus::bad_mac:
      return "bad_mac";
  }
  return "unknown";
}

Encoded encode(const SensorPacket& packet, std::span<std::uint8_t> buffer) noexcept {
  if (buffer.size() < kSensorPacketSize) {
    return {CodecStatus::buffer_too_small, "buffer smaller than a sensor packet"};
  }
  if (const Encoded check = wire::check_encodable(packet); !check.ok()) return check;
  return encode_v1(packet, PacketType::sensor, buffer);
}

Encoded encode(const CommandPacket& packet, std::span<std::uint8_t> buffer) noexcept {
  if (buffer.size() < kCommandPacketSize) {
    return {CodecStatus::buffer_too_small, "buffer smaller than a command packet"};
  }
  const Encoded check = wire::check_encodable(packet, WireCommandMode::safe_stop);
  if (!check.ok()) return check;
  return encode_v1(packet, PacketType::command, buffer);
}

Decoded<SensorPacket> decode_sensor(std::span<const std::uint8_t> datagram) noexcept {
  Decoded<SensorPacket> result;
  take_header(wire::check_frame(datagram, PacketType::sensor, kFramingV1), result);
  if (!result.ok()) return result;
  const wire::FrameCheck payload = wire::read_payload(datagram.data() + kHeaderSize, result.packet);
  result.status = payload.status;
  result.message = payload.message;
  return result;
}

Decoded<CommandPacket> decode_command(std::span<const std::uint8_t> datagram) noexcept {
  Decoded<CommandPacket> result;
  take_header(wire::check_frame(datagram, PacketType::command, kFramingV1), result);
  if (!result.ok()) return result;
  const wire::FrameCheck payload =
      wire::read_payload(datagram.data() + kHeaderSize, WireCommandMode::safe_stop, result.packet);
  result.status = payload.status;
  result.message = payload.message;
  return result;
}

}  // namespace furrow::udp
