// Wire protocol v2: the documented layout, a known-answer MAC, round trips, and that every
// altered byte, another key, a cut or an extended datagram is refused with its exact status.
#include "furrow/udp/authenticated_codec.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <cstdio>
#include <string>

#include "packet_builders.hpp"

namespace furrow::udp {
namespace {

using testing::sample_command_packet;
using testing::sample_sensor_packet;
using testing::test_key;

using Buffer = std::array<std::uint8_t, kMaxDatagramSize>;

std::span<const std::uint8_t> first(const Buffer& bytes, std::size_t size) {
  return std::span<const std::uint8_t>(bytes.data(), size);
}

SensorPacket session_sensor_packet() {
  SensorPacket packet = sample_sensor_packet(7, 1'000'000'000);
  packet.session = 0x1122334455667788;
  packet.peer_session = 0x99AABBCCDDEEFF00;
  return packet;
}

std::string hex(std::span<const std::uint8_t> bytes) {
  std::string text;
  char digits[3];
  for (const std::uint8_t byte : bytes) {
    std::snprintf(digits, sizeof(digits), "%02x", byte);
    text += digits;
  }
  return text;
}

TEST(AuthenticatedCodec, PacketSizesAreThoseOfTheDocumentedLayout) {
  EXPECT_EQ(kHeaderSizeV2, 40u);
  EXPECT_EQ(kMacSize, 32u);
  EXPECT_EQ(kSensorPacketSizeV2, 148u);
  EXPECT_EQ(kCommandPacketSizeV2, 104u);
}

TEST(AuthenticatedCodec, MacIsHmacSha512TruncatedTo256BitsOverHeaderAndPayload) {
  Buffer bytes{};
  const Encoded encoded = encode_v2(session_sensor_packet(), test_key(), bytes);
  ASSERT_TRUE(encoded.ok()) << encoded.message;
  ASSERT_EQ(encoded.size, 148u);
  EXPECT_EQ(bytes[4], 2u);  // version 2, little-endian
  EXPECT_EQ(bytes[5], 0u);
  EXPECT_EQ(hex(first(bytes, 40).subspan(24, 16)), "887766554433221100ffeeddccbbaa99");
  // Computed independently: Python's hmac.new(bytes(range(32)), bytes[0:116],
  // hashlib.sha512).digest()[:32].
  EXPECT_EQ(hex(first(bytes, 148).subspan(116)),
            "9d954446902d2fb58ee3fe0571fa9ea014602957a13a41efe0c8b0c4b08179f5");
}

TEST(AuthenticatedCodec, SensorAndCommandPacketsRoundTripWithTheirSessions) {
  Buffer bytes{};
  const Encoded sensor = encode_v2(session_sensor_packet(), test_key(), bytes);
  const Decoded<SensorPacket> decoded = decode_sensor_v2(first(bytes, sensor.size), test_key());
  ASSERT_TRUE(decoded.ok()) << decoded.message;
  EXPECT_EQ(decoded.packet.session, 0x1122334455667788u);
  EXPECT_EQ(decoded.packet.peer_session, 0x99AABBCCDDEEFF00u);
  EXPECT_EQ(decoded.packet.sequence, 7u);
  EXPECT_EQ(decoded.packet.outputs[7], 61.0);

  CommandPacket command = sample_command_packet(3);
  command.mode = WireCommandMode::hello;
  command.session = 42;
  command.peer_session = 43;
  const Encoded sent = encode_v2(command, test_key(), bytes);
  ASSERT_EQ(sent.size, 104u);
  const Decoded<CommandPacket> received = decode_command_v2(first(bytes, sent.size), test_key());
  ASSERT_TRUE(received.ok()) << received.message;
  EXPECT_EQ(received.packet.mode, WireCommandMode::hello);
  EXPECT_EQ(received.packet.session, 42u);
  EXPECT_EQ(received.packet.peer_session, 43u);
  EXPECT_EQ(received.packet.hp_pct, 62.5);
  EXPECT_EQ(received.packet.sensor_sequence_echo, 41u);
}

TEST(AuthenticatedCodec, EveryAlteredBitUnderTheMacIsABadMac) {
  Buffer bytes{};
  const std::size_t size = encode_v2(session_sensor_packet(), test_key(), bytes).size;
  int refused = 0;
  // Bytes 0-7 hold magic, version and type, checked before the MAC; the length (20-23) is
  // checked against the type first; every other byte is under the MAC or is the MAC.
  for (std::size_t i = 8; i < size; ++i) {
    Buffer altered = bytes;
    altered[i] ^= 0x10;
    const Decoded<SensorPacket> decoded = decode_sensor_v2(first(altered, size), test_key());
    if (decoded.status == CodecStatus::bad_mac)
      ++refused;
    else if (i >= 20 && i < 24)
      EXPECT_EQ(decoded.status, CodecStatus::bad_length) << i;
    else
      ADD_FAILURE() << "byte " << i << ": " << codec_status_name(decoded.status);
  }
  EXPECT_EQ(refused, static_cast<int>(size) - 8 - 4);
  Buffer type_changed = bytes;
  type_changed[6] = 2;  // claims to be a command: the length no longer fits
  EXPECT_EQ(decode_sensor_v2(first(type_changed, size), test_key()).status,
            CodecStatus::bad_length);
}

TEST(AuthenticatedCodec, AnotherKeyIsABadMacWithItsMessage) {
  Buffer bytes{};
  const std::size_t size = encode_v2(session_sensor_packet(), test_key(), bytes).size;
  const Decoded<SensorPacket> decoded = decode_sensor_v2(first(bytes, size), test_key(1));
  EXPECT_EQ(decoded.status, CodecStatus::bad_mac);
  EXPECT_EQ(decoded.message,
            "MAC does not match header and payload (forged, altered, or another key)");
  EXPECT_EQ(codec_status_name(CodecStatus::bad_mac), "bad_mac");
  // The negative control: the right key accepts the same bytes.
  EXPECT_TRUE(decode_sensor_v2(first(bytes, size), test_key()).ok());
}

TEST(AuthenticatedCodec, CutExtendedAndOtherVersionDatagramsAreRefusedBeforeTheMac) {
  Buffer bytes{};
  const std::size_t size = encode_v2(session_sensor_packet(), test_key(), bytes).size;
  EXPECT_EQ(decode_sensor_v2(first(bytes, 5), test_key()).status, CodecStatus::too_short);
  const Decoded<SensorPacket> cut = decode_sensor_v2(first(bytes, 60), test_key());
  EXPECT_EQ(cut.status, CodecStatus::too_short);
  EXPECT_EQ(cut.message, "datagram shorter than a header and a MAC");
  EXPECT_EQ(decode_sensor_v2(first(bytes, size - 1), test_key()).status, CodecStatus::bad_length);
  EXPECT_EQ(decode_sensor_v2(first(bytes, size + 1), test_key()).status, CodecStatus::bad_length);

  Buffer v1{};
  const std::size_t v1_size = encode(sample_sensor_packet(), v1).size;
  const Decoded<SensorPacket> old = decode_sensor_v2(first(v1, v1_size), test_key());
  EXPECT_EQ(old.status, CodecStatus::unsupported_version);
  EXPECT_EQ(old.message, "protocol version is not 2");
  EXPECT_EQ(decode_sensor(first(bytes, size)).status, CodecStatus::unsupported_version);
}

TEST(AuthenticatedCodec, AnAuthenticPacketOfTheOtherTypeIsTheWrongType) {
  Buffer bytes{};
  const std::size_t size = encode_v2(sample_command_packet(), test_key(), bytes).size;
  EXPECT_EQ(decode_sensor_v2(first(bytes, size), test_key()).status, CodecStatus::wrong_type);
}

TEST(AuthenticatedCodec, EncodingRefusesWhatDecodingWouldRefuse) {
  Buffer bytes{};
  SensorPacket sensor = sample_sensor_packet();
  sensor.outputs[4] = std::nan("");
  EXPECT_EQ(encode_v2(sensor, test_key(), bytes).status, CodecStatus::non_finite_value);
  CommandPacket command = sample_command_packet();
  command.mode = static_cast<WireCommandMode>(3);
  EXPECT_EQ(encode_v2(command, test_key(), bytes).status, CodecStatus::bad_field);
  std::array<std::uint8_t, kCommandPacketSizeV2 - 1> small{};
  EXPECT_EQ(encode_v2(sample_command_packet(), test_key(), small).status,
            CodecStatus::buffer_too_small);
  // v1 has no hello.
  command.mode = WireCommandMode::hello;
  EXPECT_EQ(encode(command, bytes).status, CodecStatus::bad_field);
}

}  // namespace
}  // namespace furrow::udp
