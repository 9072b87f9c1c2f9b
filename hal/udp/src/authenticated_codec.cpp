#include "furrow/udp/authenticated_codec.hpp"

#include <sodium.h>

#include "byte_order.hpp"
#include "packet_layout.hpp"

namespace furrow::udp {

static_assert(kMacSize == crypto_auth_BYTES);
static_assert(kLinkKeySize == crypto_auth_KEYBYTES);

namespace {

bool mac_matches(std::span<const std::uint8_t> covered, const std::uint8_t* trailer,
                 const void* context) noexcept {
  const auto* key = static_cast<const LinkKey*>(context);
  return crypto_auth_verify(trailer, covered.data(), covered.size(), key->data()) == 0;
}

wire::Framing framing_v2(const LinkKey& key) noexcept {
  return {kProtocolVersionV2,
          kHeaderSizeV2,
          kMacSize,
          "datagram shorter than a header and a MAC",
          "protocol version is not 2",
          CodecStatus::bad_mac,
          "MAC does not match header and payload (forged, altered, or another key)",
          &mac_matches,
          &key};
}

template <class Packet>
Encoded seal(const Packet& packet, PacketType type, const LinkKey& key,
             std::span<std::uint8_t> buffer) noexcept {
  std::uint8_t* bytes = buffer.data();
  wire::write_common_header(bytes, kProtocolVersionV2, type, packet.sequence, packet.timestamp_ns);
  wire::put_u64(bytes + header_offset::session, packet.session);
  wire::put_u64(bytes + header_offset::peer_session, packet.peer_session);
  wire::write_payload(packet, bytes + kHeaderSizeV2);
  const std::size_t covered = kHeaderSizeV2 + wire::payload_size_of(type);
  crypto_auth(bytes + covered, bytes, covered, key.data());
  return {CodecStatus::ok, {}, covered + kMacSize};
}

template <class Packet>
bool open_frame(std::span<const std::uint8_t> datagram, PacketType type, const LinkKey& key,
                Decoded<Packet>& result) noexcept {
  const wire::FrameCheck frame = wire::check_frame(datagram, type, framing_v2(key));
  result.status = frame.status;
  result.message = frame.message;
  if (!result.ok()) return false;
  result.packet.sequence = frame.sequence;
  result.packet.timestamp_ns = frame.timestamp_ns;
  result.packet.session = wire::get_u64(datagram.data() + header_offset::session);
  result.packet.peer_session = wire::get_u64(datagram.data() + header_offset::peer_session);
  return true;
}

}  // namespace

Encoded encode_v2(const SensorPacket& packet, const LinkKey& key,
                  std::span<std::uint8_t> buffer) noexcept {
  if (buffer.size() < kSensorPacketSizeV2) {
    return {CodecStatus::buffer_too_small, "buffer smaller than a v2 sensor packet"};
  }
  if (const Encoded check = wire::check_encodable(packet); !check.ok()) return check;
  return seal(packet, PacketType::sensor, key, buffer);
}

Encoded encode_v2(const CommandPacket& packet, const LinkKey& key,
                  std::span<std::uint8_t> buffer) noexcept {
  if (buffer.size() < kCommandPacketSizeV2) {
    return {CodecStatus::buffer_too_small, "buffer smaller than a v2 command packet"};
  }
  const Encoded check = wire::check_encodable(packet, WireCommandMode::hello);
  if (!check.ok()) return check;
  return seal(packet, PacketType::command, key, buffer);
}

Decoded<SensorPacket> decode_sensor_v2(std::span<const std::uint8_t> datagram,
                                       const LinkKey& key) noexcept {
  Decoded<SensorPacket> result;
  if (!open_frame(datagram, PacketType::sensor, key, result)) return result;
  const wire::FrameCheck payload =
      wire::read_payload(datagram.data() + kHeaderSizeV2, result.packet);
  result.status = payload.status;
  result.message = payload.message;
  return result;
}

Decoded<CommandPacket> decode_command_v2(std::span<const std::uint8_t> datagram,
                                         const LinkKey& key) noexcept {
  Decoded<CommandPacket> result;
  if (!open_frame(datagram, PacketType::command, key, result)) return result;
  const wire::FrameCheck payload =
      wire::read_payload(datagram.data() + kHeaderSizeV2, WireCommandMode::hello, result.packet);
  result.status = payload.status;
  result.message = payload.message;
  return result;
}

}  // namespace furrow::udp
