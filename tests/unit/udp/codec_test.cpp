// The wire codec: byte layout, round trips, and the exact status of every malformed packet.
#include "furrow/udp/codec.hpp"

#include <gtest/gtest.h>

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include "packet_builders.hpp"

namespace furrow::udp {
namespace {

using testing::encode_into;
using testing::resign;
using testing::sample_command_packet;
using testing::sample_sensor_packet;

using Buffer = std::array<std::uint8_t, kMaxDatagramSize>;

std::uint64_t u64_at(const Buffer& bytes, std::size_t offset) {
  std::uint64_t value = 0;
  for (int i = 0; i < 8; ++i) value |= static_cast<std::uint64_t>(bytes[offset + i]) << (8 * i);
  return value;
}

void put_u32(Buffer& bytes, std::size_t offset, std::uint32_t value) {
  for (int i = 0; i < 4; ++i) bytes[offset + i] = static_cast<std::uint8_t>(value >> (8 * i));
}

std::span<const std::uint8_t> first(const Buffer& bytes, std::size_t size) {
  return std::span<const std::uint8_t>(bytes.data(), size);
}

TEST(Codec, PacketSizesAreThoseOfTheDocumentedLayout) {
  EXPECT_EQ(kHeaderSize, 24u);
  EXPECT_EQ(kSensorPacketSize, 104u);
  EXPECT_EQ(kCommandPacketSize, 60u);
}

TEST(Codec, WritesTheSensorPacketLittleEndianAtTheDocumentedOffsets) {
  Buffer bytes{};
  ASSERT_EQ(encode_into(sample_sensor_packet(0x01020304u, 0x1122334455667788ull), bytes),
            kSensorPacketSize);
  EXPECT_EQ(bytes[0], 'F');
  EXPECT_EQ(bytes[1], 'R');
  EXPECT_EQ(bytes[2], 'W');
  EXPECT_EQ(bytes[3], 'P');
  EXPECT_EQ(bytes[4], 1);  // version, low byte first
  EXPECT_EQ(bytes[5], 0);
  EXPECT_EQ(bytes[6], 1);  // type sensor
  EXPECT_EQ(bytes[7], 0);
  EXPECT_EQ(bytes[8], 0x04);  // sequence
  EXPECT_EQ(bytes[11], 0x01);
  EXPECT_EQ(bytes[12], 0x88);  // timestamp
  EXPECT_EQ(bytes[19], 0x11);
  EXPECT_EQ(bytes[20], 76);  // payload length
  EXPECT_EQ(bytes[21], 0);
  EXPECT_EQ(u64_at(bytes, 24 + sensor_offset::tractor_x_m), std::bit_cast<std::uint64_t>(12.5));
  EXPECT_EQ(u64_at(bytes, 24 + sensor_offset::beta_rad), std::bit_cast<std::uint64_t>(0.1));
  EXPECT_EQ(bytes[24 + sensor_offset::tractor_fix], 2);
  EXPECT_EQ(bytes[24 + sensor_offset::valid_bits], 0xFF);
  EXPECT_EQ(bytes[24 + sensor_offset::valid_bits + 1], 0x01);
  const std::uint32_t crc = crc32(first(bytes, 100));
  EXPECT_EQ(bytes[100], static_cast<std::uint8_t>(crc));
  EXPECT_EQ(bytes[103], static_cast<std::uint8_t>(crc >> 24));
}

TEST(Codec, SensorPacketRoundTripsBitForBit) {
  SensorPacket packet = sample_sensor_packet(0xFFFFFFFFu, 0xFFFFFFFFFFFFFFFFull);
  packet.trailer_fix = FixQuality::float_rtk;
  packet.valid_bits = 0b1'0101'0110;
  packet.outputs[model::output::xt] = std::numeric_limits<double>::quiet_NaN();  // invalid: sent
  packet.outputs[model::output::v] = -0.0;
  packet.outputs[model::output::hp] = std::numeric_limits<double>::denorm_min();
  Buffer bytes{};
  ASSERT_EQ(encode_into(packet, bytes), kSensorPacketSize);
  const Decoded<SensorPacket> decoded = decode_sensor(first(bytes, kSensorPacketSize));
  ASSERT_TRUE(decoded.ok()) << decoded.message;
  EXPECT_TRUE(decoded.message.empty());
  EXPECT_EQ(decoded.packet.sequence, packet.sequence);
  EXPECT_EQ(decoded.packet.timestamp_ns, packet.timestamp_ns);
  EXPECT_EQ(decoded.packet.tractor_fix, FixQuality::fixed_rtk);
  EXPECT_EQ(decoded.packet.trailer_fix, FixQuality::float_rtk);
  EXPECT_EQ(decoded.packet.valid_bits, packet.valid_bits);
  for (int j = 0; j < model::kOutputSize; ++j) {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(decoded.packet.outputs[j]),
              std::bit_cast<std::uint64_t>(packet.outputs[j]))
        << model::kOutputNames[j];
  }
}

TEST(Codec, CommandPacketRoundTrips) {
  CommandPacket packet = sample_command_packet(99);
  packet.mode = WireCommandMode::safe_stop;
  Buffer bytes{};
  ASSERT_EQ(encode_into(packet, bytes), kCommandPacketSize);
  EXPECT_EQ(bytes[6], 2);
  EXPECT_EQ(bytes[20], 32);
  EXPECT_EQ(bytes[24 + command_offset::mode], 1);
  const Decoded<CommandPacket> decoded = decode_command(first(bytes, kCommandPacketSize));
  ASSERT_TRUE(decoded.ok()) << decoded.message;
  EXPECT_EQ(decoded.packet.sequence, 99u);
  EXPECT_EQ(decoded.packet.timestamp_ns, packet.timestamp_ns);
  EXPECT_EQ(decoded.packet.delta_t_rad, 0.125);
  EXPECT_EQ(decoded.packet.delta_i_rad, -0.0625);
  EXPECT_EQ(decoded.packet.hp_pct, 62.5);
  EXPECT_EQ(decoded.packet.mode, WireCommandMode::safe_stop);
  EXPECT_EQ(decoded.packet.sensor_sequence_echo, 41u);
}

TEST(Codec, EncodingRefusesASmallBufferNonFiniteValuesAndBadEnums) {
  std::array<std::uint8_t, kSensorPacketSize - 1> small{};
  EXPECT_EQ(encode(sample_sensor_packet(), small).status, CodecStatus::buffer_too_small);
  std::array<std::uint8_t, kCommandPacketSize - 1> small_command{};
  EXPECT_EQ(encode(sample_command_packet(), small_command).status, CodecStatus::buffer_too_small);

  Buffer bytes{};
  SensorPacket sensor = sample_sensor_packet();
  sensor.outputs[model::output::beta] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(encode(sensor, bytes).status, CodecStatus::non_finite_value);
  sensor = sample_sensor_packet();
  sensor.valid_bits = 0x200;
  EXPECT_EQ(encode(sensor, bytes).status, CodecStatus::bad_field);
  sensor = sample_sensor_packet();
  sensor.tractor_fix = static_cast<FixQuality>(3);
  EXPECT_EQ(encode(sensor, bytes).status, CodecStatus::bad_field);

  CommandPacket command = sample_command_packet();
  command.hp_pct = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(encode(command, bytes).status, CodecStatus::non_finite_value);
  command = sample_command_packet();
  command.mode = static_cast<WireCommandMode>(2);
  EXPECT_EQ(encode(command, bytes).status, CodecStatus::bad_field);
}

struct MalformedCase {
  const char* name;
  CodecStatus status;
  const char* message;
};

/// Decodes a sample sensor packet after `edit` changed its bytes; returns what decode says.
template <class Edit>
Decoded<SensorPacket> decode_edited_sensor(Edit edit, bool resign_after = false) {
  Buffer bytes{};
  std::size_t size = encode_into(sample_sensor_packet(), bytes);
  edit(bytes, size);
  if (resign_after) resign(std::span<std::uint8_t>(bytes.data(), size));
  return decode_sensor(first(bytes, size));
}

void expect_status(const Decoded<SensorPacket>& decoded, CodecStatus status,
                   std::string_view message) {
  EXPECT_EQ(codec_status_name(decoded.status), codec_status_name(status));
  EXPECT_EQ(decoded.message, message);
}

TEST(Codec, RejectsEachMalformedSensorPacketWithItsOwnStatusAndMessage) {
  auto nothing = [](Buffer&, std::size_t&) {};
  expect_status(decode_sensor({}), CodecStatus::too_short,
                "datagram shorter than a header and a CRC");
  expect_status(decode_edited_sensor([](Buffer&, std::size_t& size) { size = 27; }),
                CodecStatus::too_short, "datagram shorter than a header and a CRC");
  expect_status(decode_edited_sensor([](Buffer& b, std::size_t&) { b[0] = 'X'; }),
                CodecStatus::bad_magic, "magic is not 'FRWP'");
  expect_status(decode_edited_sensor([](Buffer& b, std::size_t&) { b[4] = 2; }),
                CodecStatus::unsupported_version, "protocol version is not 1");
  expect_status(decode_edited_sensor([](Buffer& b, std::size_t&) { b[5] = 1; }),
                CodecStatus::unsupported_version, "protocol version is not 1");
  expect_status(decode_edited_sensor([](Buffer& b, std::size_t&) { b[6] = 3; }),
                CodecStatus::unknown_type, "packet type is neither sensor (1) nor command (2)");
  expect_status(decode_edited_sensor([](Buffer& b, std::size_t&) { b[6] = 0; }),
                CodecStatus::unknown_type, "packet type is neither sensor (1) nor command (2)");
  expect_status(decode_edited_sensor([](Buffer& b, std::size_t&) { put_u32(b, 20, 77); }),
                CodecStatus::bad_length, "payload length does not match the packet type");
  // A length field of 2^32 - 1 must not be added to anything that could wrap.
  expect_status(decode_edited_sensor([](Buffer& b, std::size_t&) { put_u32(b, 20, 0xFFFFFFFF); }),
                CodecStatus::bad_length, "payload length does not match the packet type");
  expect_status(decode_edited_sensor([](Buffer&, std::size_t& size) { size -= 1; }),
                CodecStatus::bad_length, "datagram size does not match the payload length");
  expect_status(decode_edited_sensor([](Buffer&, std::size_t& size) { size += 1; }),
                CodecStatus::bad_length, "datagram size does not match the payload length");
  expect_status(decode_edited_sensor([](Buffer& b, std::size_t&) { b[30] ^= 0x01; }),
                CodecStatus::bad_crc, "CRC-32 does not match header and payload");
  expect_status(decode_edited_sensor([](Buffer& b, std::size_t& size) { b[size - 1] ^= 0x80; }),
                CodecStatus::bad_crc, "CRC-32 does not match header and payload");
  expect_status(decode_edited_sensor(
                    [](Buffer& b, std::size_t&) { b[24 + sensor_offset::tractor_fix] = 3; }, true),
                CodecStatus::bad_field, "fix quality is not none, float or fixed");
  expect_status(
      decode_edited_sensor(
          [](Buffer& b, std::size_t&) { b[24 + sensor_offset::trailer_fix] = 0xFF; }, true),
      CodecStatus::bad_field, "fix quality is not none, float or fixed");
  expect_status(
      decode_edited_sensor(
          [](Buffer& b, std::size_t&) { b[24 + sensor_offset::valid_bits + 1] |= 0x02; }, true),
      CodecStatus::bad_field, "valid bits beyond the output vector are set");
  // NaN in the speed slot (offset 32), whose valid bit is set.
  expect_status(decode_edited_sensor(
                    [](Buffer& b, std::size_t&) {
                      b[24 + sensor_offset::speed_mps + 7] = 0x7F;
                      b[24 + sensor_offset::speed_mps + 6] = 0xF8;
                    },
                    true),
                CodecStatus::non_finite_value, "a valid sensor value is not finite");
  expect_status(decode_edited_sensor(nothing), CodecStatus::ok, "");
}

TEST(Codec, AcceptsANonFiniteValueWhoseValidBitIsClear) {
  SensorPacket packet = sample_sensor_packet();
  packet.outputs[model::output::beta] = std::numeric_limits<double>::infinity();
  packet.valid_bits = kValidBitsMask & ~(1u << model::output::beta);
  Buffer bytes{};
  ASSERT_EQ(encode_into(packet, bytes), kSensorPacketSize);
  const Decoded<SensorPacket> decoded = decode_sensor(first(bytes, kSensorPacketSize));
  ASSERT_TRUE(decoded.ok());
  EXPECT_FALSE(decoded.packet.valid(model::output::beta));
  EXPECT_TRUE(decoded.packet.valid(model::output::hp));
}

TEST(Codec, TellsAPacketOfTheOtherTypeFromAMalformedOne) {
  Buffer bytes{};
  const std::size_t command_size = encode_into(sample_command_packet(), bytes);
  const Decoded<SensorPacket> as_sensor = decode_sensor(first(bytes, command_size));
  EXPECT_EQ(as_sensor.status, CodecStatus::wrong_type);
  EXPECT_EQ(as_sensor.message, "a command packet where a sensor packet was expected");

  const std::size_t sensor_size = encode_into(sample_sensor_packet(), bytes);
  const Decoded<CommandPacket> as_command = decode_command(first(bytes, sensor_size));
  EXPECT_EQ(as_command.status, CodecStatus::wrong_type);
  EXPECT_EQ(as_command.message, "a sensor packet where a command packet was expected");
}

TEST(Codec, RejectsEachMalformedCommandPacketWithItsOwnStatus) {
  Buffer bytes{};
  auto decode_edited = [&](auto edit) {
    const std::size_t size = encode_into(sample_command_packet(), bytes);
    edit();
    resign(std::span<std::uint8_t>(bytes.data(), size));
    return decode_command(first(bytes, size));
  };
  Decoded<CommandPacket> decoded = decode_edited([&] { bytes[24 + command_offset::mode] = 2; });
  EXPECT_EQ(decoded.status, CodecStatus::bad_field);
  EXPECT_EQ(decoded.message, "command mode is neither run (0) nor safe_stop (1)");
  decoded = decode_edited([&] { bytes[24 + command_offset::reserved + 2] = 1; });
  EXPECT_EQ(decoded.status, CodecStatus::bad_field);
  EXPECT_EQ(decoded.message, "reserved command bytes are not zero");
  decoded = decode_edited([&] {  // -NaN
    bytes[24 + command_offset::hp_pct + 7] = 0xFF;
    bytes[24 + command_offset::hp_pct + 6] = 0xFF;
  });
  EXPECT_EQ(decoded.status, CodecStatus::non_finite_value);
  EXPECT_EQ(decoded.message, "a command value is not finite");
  decoded = decode_edited([&] {});
  EXPECT_TRUE(decoded.ok());

  const std::size_t size = encode_into(sample_command_packet(), bytes);
  EXPECT_EQ(decode_command(first(bytes, size - 1)).status, CodecStatus::bad_length);
  EXPECT_EQ(decode_command(first(bytes, 10)).status, CodecStatus::too_short);
  bytes[40] ^= 0x10;
  EXPECT_EQ(decode_command(first(bytes, size)).status, CodecStatus::bad_crc);
}

TEST(Codec, NamesEveryStatus) {
  for (std::size_t i = 0; i < kCodecStatusCount; ++i) {
    EXPECT_NE(codec_status_name(static_cast<CodecStatus>(i)), "unknown") << i;
  }
  EXPECT_EQ(codec_status_name(CodecStatus::bad_crc), "bad_crc");
}

}  // namespace
}  // namespace furrow::udp
