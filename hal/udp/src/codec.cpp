#include "furrow/udp/codec.hpp"

#include <bit>
#include <cmath>
#include <cstring>

#include "furrow/udp/crc32.hpp"

namespace furrow::udp {

namespace {

void put_u8(std::uint8_t* at, std::uint8_t value) noexcept {
  at[0] = value;
}

void put_u16(std::uint8_t* at, std::uint16_t value) noexcept {
  at[0] = static_cast<std::uint8_t>(value);
  at[1] = static_cast<std::uint8_t>(value >> 8);
}

void put_u32(std::uint8_t* at, std::uint32_t value) noexcept {
  for (int i = 0; i < 4; ++i) at[i] = static_cast<std::uint8_t>(value >> (8 * i));
}

void put_u64(std::uint8_t* at, std::uint64_t value) noexcept {
  for (int i = 0; i < 8; ++i) at[i] = static_cast<std::uint8_t>(value >> (8 * i));
}

void put_f64(std::uint8_t* at, double value) noexcept {
  put_u64(at, std::bit_cast<std::uint64_t>(value));
}

std::uint16_t get_u16(const std::uint8_t* at) noexcept {
  return static_cast<std::uint16_t>(at[0] | (at[1] << 8));
}

std::uint32_t get_u32(const std::uint8_t* at) noexcept {
  std::uint32_t value = 0;
  for (int i = 0; i < 4; ++i) value |= static_cast<std::uint32_t>(at[i]) << (8 * i);
  return value;
}

std::uint64_t get_u64(const std::uint8_t* at) noexcept {
  std::uint64_t value = 0;
  for (int i = 0; i < 8; ++i) value |= static_cast<std::uint64_t>(at[i]) << (8 * i);
  return value;
}

double get_f64(const std::uint8_t* at) noexcept {
  return std::bit_cast<double>(get_u64(at));
}

std::size_t payload_size_of(PacketType type) noexcept {
  return type == PacketType::sensor ? kSensorPayloadSize : kCommandPayloadSize;
}

void write_header(std::uint8_t* at, PacketType type, std::uint32_t sequence,
                  std::uint64_t timestamp_ns) noexcept {
  std::memcpy(at + header_offset::magic, kMagic, sizeof(kMagic));
  put_u16(at + header_offset::version, kProtocolVersion);
  put_u16(at + header_offset::type, static_cast<std::uint16_t>(type));
  put_u32(at + header_offset::sequence, sequence);
  put_u64(at + header_offset::timestamp_ns, timestamp_ns);
  put_u32(at + header_offset::payload_length, static_cast<std::uint32_t>(payload_size_of(type)));
}

void write_crc(std::uint8_t* packet, std::size_t crc_offset) noexcept {
  put_u32(packet + crc_offset, crc32(std::span<const std::uint8_t>(packet, crc_offset)));
}

bool valid_fix(std::uint8_t fix) noexcept {
  return fix <= static_cast<std::uint8_t>(FixQuality::fixed_rtk);
}

struct HeaderCheck {
  CodecStatus status = CodecStatus::ok;
  std::string_view message{};
  std::uint32_t sequence = 0;
  std::uint64_t timestamp_ns = 0;
};

/// Everything common to both packet types, in a fixed order: size, magic, version, type,
/// lengths, CRC, then whether the type is the one expected.
HeaderCheck check_header(std::span<const std::uint8_t> datagram, PacketType expected) noexcept {
  if (datagram.size() < kMinimumPacketSize) {
    return {CodecStatus::too_short, "datagram shorter than a header and a CRC"};
  }
  const std::uint8_t* bytes = datagram.data();
  if (std::memcmp(bytes + header_offset::magic, kMagic, sizeof(kMagic)) != 0) {
    return {CodecStatus::bad_magic, "magic is not 'FRWP'"};
  }
  if (get_u16(bytes + header_offset::version) != kProtocolVersion) {
    return {CodecStatus::unsupported_version, "protocol version is not 1"};
  }
  const std::uint16_t type_code = get_u16(bytes + header_offset::type);
  if (type_code != static_cast<std::uint16_t>(PacketType::sensor) &&
      type_code != static_cast<std::uint16_t>(PacketType::command)) {
    return {CodecStatus::unknown_type, "packet type is neither sensor (1) nor command (2)"};
  }
  const auto type = static_cast<PacketType>(type_code);
  const std::uint32_t payload_length = get_u32(bytes + header_offset::payload_length);
  if (payload_length != payload_size_of(type)) {
    return {CodecStatus::bad_length, "payload length does not match the packet type"};
  }
  if (datagram.size() != kHeaderSize + payload_length + kCrcSize) {
    return {CodecStatus::bad_length, "datagram size does not match the payload length"};
  }
  const std::size_t crc_offset = kHeaderSize + payload_length;
  if (crc32(datagram.first(crc_offset)) != get_u32(bytes + crc_offset)) {
    return {CodecStatus::bad_crc, "CRC-32 does not match header and payload"};
  }
  if (type != expected) {
    return {CodecStatus::wrong_type, expected == PacketType::sensor
                                         ? "a command packet where a sensor packet was expected"
                                         : "a sensor packet where a command packet was expected"};
  }
  return {CodecStatus::ok,
          {},
          get_u32(bytes + header_offset::sequence),
          get_u64(bytes + header_offset::timestamp_ns)};
}

constexpr std::size_t kSensorValueOffsets[model::kOutputSize] = {
    sensor_offset::tractor_x_m, sensor_offset::tractor_y_m, sensor_offset::trailer_x_m,
    sensor_offset::trailer_y_m, sensor_offset::speed_mps,   sensor_offset::delta_t_rad,
    sensor_offset::delta_i_rad, sensor_offset::hp_pct,      sensor_offset::beta_rad};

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
  }
  return "unknown";
}

Encoded encode(const SensorPacket& packet, std::span<std::uint8_t> buffer) noexcept {
  if (buffer.size() < kSensorPacketSize) {
    return {CodecStatus::buffer_too_small, "buffer smaller than a sensor packet"};
  }
  if ((packet.valid_bits & ~kValidBitsMask) != 0) {
    return {CodecStatus::bad_field, "valid bits beyond the output vector are set"};
  }
  if (!valid_fix(static_cast<std::uint8_t>(packet.tractor_fix)) ||
      !valid_fix(static_cast<std::uint8_t>(packet.trailer_fix))) {
    return {CodecStatus::bad_field, "fix quality is not none, float or fixed"};
  }
  for (int j = 0; j < model::kOutputSize; ++j) {
    if (packet.valid(j) && !std::isfinite(packet.outputs[j])) {
      return {CodecStatus::non_finite_value, "a valid sensor value is not finite"};
    }
  }
  std::uint8_t* bytes = buffer.data();
  write_header(bytes, PacketType::sensor, packet.sequence, packet.timestamp_ns);
  std::uint8_t* payload = bytes + kHeaderSize;
  for (int j = 0; j < model::kOutputSize; ++j) {
    put_f64(payload + kSensorValueOffsets[j], packet.outputs[j]);
  }
  put_u8(payload + sensor_offset::tractor_fix, static_cast<std::uint8_t>(packet.tractor_fix));
  put_u8(payload + sensor_offset::trailer_fix, static_cast<std::uint8_t>(packet.trailer_fix));
  put_u16(payload + sensor_offset::valid_bits, packet.valid_bits);
  write_crc(bytes, kHeaderSize + kSensorPayloadSize);
  return {CodecStatus::ok, {}, kSensorPacketSize};
}

Encoded encode(const CommandPacket& packet, std::span<std::uint8_t> buffer) noexcept {
  if (buffer.size() < kCommandPacketSize) {
    return {CodecStatus::buffer_too_small, "buffer smaller than a command packet"};
  }
  if (packet.mode != WireCommandMode::run && packet.mode != WireCommandMode::safe_stop) {
    return {CodecStatus::bad_field, "command mode is neither run (0) nor safe_stop (1)"};
  }
  if (!std::isfinite(packet.delta_t_rad) || !std::isfinite(packet.delta_i_rad) ||
      !std::isfinite(packet.hp_pct)) {
    return {CodecStatus::non_finite_value, "a command value is not finite"};
  }
  std::uint8_t* bytes = buffer.data();
  write_header(bytes, PacketType::command, packet.sequence, packet.timestamp_ns);
  std::uint8_t* payload = bytes + kHeaderSize;
  put_f64(payload + command_offset::delta_t_rad, packet.delta_t_rad);
  put_f64(payload + command_offset::delta_i_rad, packet.delta_i_rad);
  put_f64(payload + command_offset::hp_pct, packet.hp_pct);
  put_u8(payload + command_offset::mode, static_cast<std::uint8_t>(packet.mode));
  std::memset(payload + command_offset::reserved, 0, 3);
  put_u32(payload + command_offset::sensor_sequence_echo, packet.sensor_sequence_echo);
  write_crc(bytes, kHeaderSize + kCommandPayloadSize);
  return {CodecStatus::ok, {}, kCommandPacketSize};
}

Decoded<SensorPacket> decode_sensor(std::span<const std::uint8_t> datagram) noexcept {
  Decoded<SensorPacket> result;
  const HeaderCheck header = check_header(datagram, PacketType::sensor);
  if (header.status != CodecStatus::ok) {
    result.status = header.status;
    result.message = header.message;
    return result;
  }
  const std::uint8_t* payload = datagram.data() + kHeaderSize;
  const std::uint8_t tractor_fix = payload[sensor_offset::tractor_fix];
  const std::uint8_t trailer_fix = payload[sensor_offset::trailer_fix];
  const std::uint16_t valid_bits = get_u16(payload + sensor_offset::valid_bits);
  if (!valid_fix(tractor_fix) || !valid_fix(trailer_fix)) {
    result.status = CodecStatus::bad_field;
    result.message = "fix quality is not none, float or fixed";
    return result;
  }
  if ((valid_bits & ~kValidBitsMask) != 0) {
    result.status = CodecStatus::bad_field;
    result.message = "valid bits beyond the output vector are set";
    return result;
  }
  SensorPacket& packet = result.packet;
  packet.sequence = header.sequence;
  packet.timestamp_ns = header.timestamp_ns;
  packet.tractor_fix = static_cast<FixQuality>(tractor_fix);
  packet.trailer_fix = static_cast<FixQuality>(trailer_fix);
  packet.valid_bits = valid_bits;
  for (int j = 0; j < model::kOutputSize; ++j) {
    packet.outputs[j] = get_f64(payload + kSensorValueOffsets[j]);
    if (packet.valid(j) && !std::isfinite(packet.outputs[j])) {
      result.status = CodecStatus::non_finite_value;
      result.message = "a valid sensor value is not finite";
      return result;
    }
  }
  return result;
}

Decoded<CommandPacket> decode_command(std::span<const std::uint8_t> datagram) noexcept {
  Decoded<CommandPacket> result;
  const HeaderCheck header = check_header(datagram, PacketType::command);
  if (header.status != CodecStatus::ok) {
    result.status = header.status;
    result.message = header.message;
    return result;
  }
  const std::uint8_t* payload = datagram.data() + kHeaderSize;
  const std::uint8_t mode = payload[command_offset::mode];
  if (mode > static_cast<std::uint8_t>(WireCommandMode::safe_stop)) {
    result.status = CodecStatus::bad_field;
    result.message = "command mode is neither run (0) nor safe_stop (1)";
    return result;
  }
  for (std::size_t i = 0; i < 3; ++i) {
    if (payload[command_offset::reserved + i] != 0) {
      result.status = CodecStatus::bad_field;
      result.message = "reserved command bytes are not zero";
      return result;
    }
  }
  CommandPacket& packet = result.packet;
  packet.sequence = header.sequence;
  packet.timestamp_ns = header.timestamp_ns;
  packet.delta_t_rad = get_f64(payload + command_offset::delta_t_rad);
  packet.delta_i_rad = get_f64(payload + command_offset::delta_i_rad);
  packet.hp_pct = get_f64(payload + command_offset::hp_pct);
  packet.mode = static_cast<WireCommandMode>(mode);
  packet.sensor_sequence_echo = get_u32(payload + command_offset::sensor_sequence_echo);
  if (!std::isfinite(packet.delta_t_rad) || !std::isfinite(packet.delta_i_rad) ||
      !std::isfinite(packet.hp_pct)) {
    result.status = CodecStatus::non_finite_value;
    result.message = "a command value is not finite";
    return result;
  }
  return result;
}

}  // namespace furrow::udp
