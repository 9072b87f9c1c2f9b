#include "packet_layout.hpp"

#include <cmath>
#include <cstring>

#include "byte_order.hpp"

namespace furrow::udp::wire {

namespace {

bool valid_fix(std::uint8_t fix) noexcept {
  return fix <= static_cast<std::uint8_t>(FixQuality::fixed_rtk);
}

constexpr std::size_t kSensorValueOffsets[model::kOutputSize] = {
    sensor_offset::tractor_x_m, sensor_offset::tractor_y_m, sensor_offset::trailer_x_m,
    sensor_offset::trailer_y_m, sensor_offset::speed_mps,   sensor_offset::delta_t_rad,
    sensor_offset::delta_i_rad, sensor_offset::hp_pct,      sensor_offset::beta_rad};

constexpr std::string_view kBadFixMessage = "fix quality is not none, float or fixed";
constexpr std::string_view kBadValidBitsMessage = "valid bits beyond the output vector are set";
constexpr std::string_view kNonFiniteSensorMessage = "a valid sensor value is not finite";
constexpr std::string_view kNonFiniteCommandMessage = "a command value is not finite";

std::string_view bad_mode_message(WireCommandMode highest_mode) noexcept {
  return highest_mode == WireCommandMode::hello
             ? "command mode is neither run (0), safe_stop (1) nor hello (2)"
             : "command mode is neither run (0) nor safe_stop (1)";
}

bool finite_command(const CommandPacket& packet) noexcept {
  return std::isfinite(packet.delta_t_rad) && std::isfinite(packet.delta_i_rad) &&
         std::isfinite(packet.hp_pct);
}

}  // namespace

std::size_t payload_size_of(PacketType type) noexcept {
  return type == PacketType::sensor ? kSensorPayloadSize : kCommandPayloadSize;
}

void write_common_header(std::uint8_t* at, std::uint16_t version, PacketType type,
                         std::uint32_t sequence, std::uint64_t timestamp_ns) noexcept {
  std::memcpy(at + header_offset::magic, kMagic, sizeof(kMagic));
  put_u16(at + header_offset::version, version);
  put_u16(at + header_offset::type, static_cast<std::uint16_t>(type));
  put_u32(at + header_offset::sequence, sequence);
  put_u64(at + header_offset::timestamp_ns, timestamp_ns);
  put_u32(at + header_offset::payload_length, static_cast<std::uint32_t>(payload_size_of(type)));
}

FrameCheck check_frame(std::span<const std::uint8_t> datagram, PacketType expected,
                       const Framing& framing) noexcept {
  // Magic and version come before the full size, so a packet of the other protocol version
  // is reported as such, whatever its size.
  constexpr std::size_t kVersionEnd = header_offset::version + 2;
  const std::uint8_t* bytes = datagram.data();
  if (datagram.size() < kVersionEnd) return {CodecStatus::too_short, framing.too_short_message};
  if (std::memcmp(bytes + header_offset::magic, kMagic, sizeof(kMagic)) != 0) {
    return {CodecStatus::bad_magic, "magic is not 'FRWP'"};
  }
  if (get_u16(bytes + header_offset::version) != framing.version) {
    return {CodecStatus::unsupported_version, framing.wrong_version_message};
  }
  if (datagram.size() < framing.header_size + framing.trailer_size) {
    return {CodecStatus::too_short, framing.too_short_message};
  }
  const std::uint16_t type_code = get_u16(bytes + header_offset::type);
  if (type_code != static_cast<std::uint16_t>(PacketType::sensor) &&
      type_code != static_cast<std::uint16_t>(PacketType::command)) {
    return {CodecStatus::unknown_type, "packet type is neither sensor (1) nor command (2)"};
  }
  const auto type = static_cast<PacketType>(type_code);
  // The length is compared with the type's before anything is added to it: no overflow.
  const std::uint32_t payload_length = get_u32(bytes + header_offset::payload_length);
  if (payload_length != payload_size_of(type)) {
    return {CodecStatus::bad_length, "payload length does not match the packet type"};
  }
  const std::size_t covered = framing.header_size + payload_length;
  if (datagram.size() != covered + framing.trailer_size) {
    return {CodecStatus::bad_length, "datagram size does not match the payload length"};
  }
  if (!framing.trailer_matches(datagram.first(covered), bytes + covered, framing.context)) {
    return {framing.trailer_failure, framing.trailer_failure_message};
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

Encoded check_encodable(const SensorPacket& packet) noexcept {
  if ((packet.valid_bits & ~kValidBitsMask) != 0) {
    return {CodecStatus::bad_field, kBadValidBitsMessage};
  }
  if (!valid_fix(static_cast<std::uint8_t>(packet.tractor_fix)) ||
      !valid_fix(static_cast<std::uint8_t>(packet.trailer_fix))) {
    return {CodecStatus::bad_field, kBadFixMessage};
  }
  for (int j = 0; j < model::kOutputSize; ++j) {
    if (packet.valid(j) && !std::isfinite(packet.outputs[j])) {
      return {CodecStatus::non_finite_value, kNonFiniteSensorMessage};
    }
  }
  return {};
}

Encoded check_encodable(const CommandPacket& packet, WireCommandMode highest_mode) noexcept {
  if (static_cast<std::uint8_t>(packet.mode) > static_cast<std::uint8_t>(highest_mode)) {
    return {CodecStatus::bad_field, bad_mode_message(highest_mode)};
  }
  if (!finite_command(packet)) return {CodecStatus::non_finite_value, kNonFiniteCommandMessage};
  return {};
}

void write_payload(const SensorPacket& packet, std::uint8_t* payload) noexcept {
  for (int j = 0; j < model::kOutputSize; ++j) {
    put_f64(payload + kSensorValueOffsets[j], packet.outputs[j]);
  }
  payload[sensor_offset::tractor_fix] = static_cast<std::uint8_t>(packet.tractor_fix);
  payload[sensor_offset::trailer_fix] = static_cast<std::uint8_t>(packet.trailer_fix);
  put_u16(payload + sensor_offset::valid_bits, packet.valid_bits);
}

void write_payload(const CommandPacket& packet, std::uint8_t* payload) noexcept {
  put_f64(payload + command_offset::delta_t_rad, packet.delta_t_rad);
  put_f64(payload + command_offset::delta_i_rad, packet.delta_i_rad);
  put_f64(payload + command_offset::hp_pct, packet.hp_pct);
  payload[command_offset::mode] = static_cast<std::uint8_t>(packet.mode);
  std::memset(payload + command_offset::reserved, 0, 3);
  put_u32(payload + command_offset::sensor_sequence_echo, packet.sensor_sequence_echo);
}

FrameCheck read_payload(const std::uint8_t* payload, SensorPacket& packet) noexcept {
  const std::uint8_t tractor_fix = payload[sensor_offset::tractor_fix];
  const std::uint8_t trailer_fix = payload[sensor_offset::trailer_fix];
  const std::uint16_t valid_bits = get_u16(payload + sensor_offset::valid_bits);
  if (!valid_fix(tractor_fix) || !valid_fix(trailer_fix)) {
    return {CodecStatus::bad_field, kBadFixMessage};
  }
  if ((valid_bits & ~kValidBitsMask) != 0) return {CodecStatus::bad_field, kBadValidBitsMessage};
  packet.tractor_fix = static_cast<FixQuality>(tractor_fix);
  packet.trailer_fix = static_cast<FixQuality>(trailer_fix);
  packet.valid_bits = valid_bits;
  for (int j = 0; j < model::kOutputSize; ++j) {
    packet.outputs[j] = get_f64(payload + kSensorValueOffsets[j]);
    if (packet.valid(j) && !std::isfinite(packet.outputs[j])) {
      return {CodecStatus::non_finite_value, kNonFiniteSensorMessage};
    }
  }
  return {};
}

FrameCheck read_payload(const std::uint8_t* payload, WireCommandMode highest_mode,
                        CommandPacket& packet) noexcept {
  const std::uint8_t mode = payload[command_offset::mode];
  if (mode > static_cast<std::uint8_t>(highest_mode)) {
    return {CodecStatus::bad_field, bad_mode_message(highest_mode)};
  }
  for (std::size_t i = 0; i < 3; ++i) {
    if (payload[command_offset::reserved + i] != 0) {
      return {CodecStatus::bad_field, "reserved command bytes are not zero"};
    }
  }
  packet.delta_t_rad = get_f64(payload + command_offset::delta_t_rad);
  packet.delta_i_rad = get_f64(payload + command_offset::delta_i_rad);
  packet.hp_pct = get_f64(payload + command_offset::hp_pct);
  packet.mode = static_cast<WireCommandMode>(mode);
  packet.sensor_sequence_echo = get_u32(payload + command_offset::sensor_sequence_echo);
  if (!finite_command(packet)) return {CodecStatus::non_finite_value, kNonFiniteCommandMessage};
  return {};
}

}  // namespace furrow::udp::wire
