#pragma once
// The vehicle gateway's wire protocol (docs/wire-protocol.md), all little-endian. Version 2
// (the default): a 40-byte header with the sender's session nonce and the echo of its peer's,
// a payload and a 32-byte MAC trailer (HMAC-SHA-512-256 under the link key). Version 1 (only
// with `insecure = true`): a 24-byte header, the same payloads and a CRC-32 trailer. This
// header holds the layout constants and the decoded packet types; codec.hpp (v1) and
// authenticated_codec.hpp (v2) convert them to and from bytes.

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "furrow/model/vehicle_layout.hpp"

namespace furrow::udp {

inline constexpr std::uint8_t kMagic[4] = {'F', 'R', 'W', 'P'};
inline constexpr std::uint16_t kProtocolVersion = 1;  ///< The unauthenticated version.
inline constexpr std::uint16_t kProtocolVersionV2 = 2;

enum class PacketType : std::uint16_t { sensor = 1, command = 2 };

/// Byte offsets of the header fields.
namespace header_offset {
inline constexpr std::size_t magic = 0;
inline constexpr std::size_t version = 4;
inline constexpr std::size_t type = 6;
inline constexpr std::size_t sequence = 8;
inline constexpr std::size_t timestamp_ns = 12;
inline constexpr std::size_t payload_length = 20;
inline constexpr std::size_t session = 24;       ///< v2 only: the sender's session nonce.
inline constexpr std::size_t peer_session = 32;  ///< v2 only: the receiver's, as last seen.
}  // namespace header_offset
inline constexpr std::size_t kHeaderSize = 24;
inline constexpr std::size_t kCrcSize = 4;
inline constexpr std::size_t kHeaderSizeV2 = 40;
inline constexpr std::size_t kMacSize = 32;  ///< crypto_auth_BYTES.

/// Byte offsets inside the sensor payload.
namespace sensor_offset {
inline constexpr std::size_t tractor_x_m = 0;
inline constexpr std::size_t tractor_y_m = 8;
inline constexpr std::size_t trailer_x_m = 16;
inline constexpr std::size_t trailer_y_m = 24;
inline constexpr std::size_t speed_mps = 32;
inline constexpr std::size_t delta_t_rad = 40;
inline constexpr std::size_t delta_i_rad = 48;
inline constexpr std::size_t hp_pct = 56;
inline constexpr std::size_t beta_rad = 64;
inline constexpr std::size_t tractor_fix = 72;
inline constexpr std::size_t trailer_fix = 73;
inline constexpr std::size_t valid_bits = 74;
}  // namespace sensor_offset
inline constexpr std::size_t kSensorPayloadSize = 76;

/// Byte offsets inside the command payload.
namespace command_offset {
inline constexpr std::size_t delta_t_rad = 0;
inline constexpr std::size_t delta_i_rad = 8;
inline constexpr std::size_t hp_pct = 16;
inline constexpr std::size_t mode = 24;
inline constexpr std::size_t reserved = 25;  ///< 3 bytes, zero.
inline constexpr std::size_t sensor_sequence_echo = 28;
}  // namespace command_offset
inline constexpr std::size_t kCommandPayloadSize = 32;

inline constexpr std::size_t kSensorPacketSize = kHeaderSize + kSensorPayloadSize + kCrcSize;
inline constexpr std::size_t kCommandPacketSize = kHeaderSize + kCommandPayloadSize + kCrcSize;
inline constexpr std::size_t kMinimumPacketSize = kHeaderSize + kCrcSize;
inline constexpr std::size_t kSensorPacketSizeV2 = kHeaderSizeV2 + kSensorPayloadSize + kMacSize;
inline constexpr std::size_t kCommandPacketSizeV2 = kHeaderSizeV2 + kCommandPayloadSize + kMacSize;
inline constexpr std::size_t kMinimumPacketSizeV2 = kHeaderSizeV2 + kMacSize;
/// Receive buffers are this large, so any oversized datagram is seen (and rejected) whole.
inline constexpr std::size_t kMaxDatagramSize = 2048;

/// GNSS receiver fix quality, per antenna.
enum class FixQuality : std::uint8_t { none = 0, float_rtk = 1, fixed_rtk = 2 };

/// Mirrors runtime::CommandMode; `hello` (v2 only) announces the core's session and actuates
/// nothing.
enum class WireCommandMode : std::uint8_t { run = 0, safe_stop = 1, hello = 2 };

/// Bit j of `valid_bits` is set when output j of furrow::model's output vector
/// (xt, yt, xi, yi, v, delta_t, delta_i, hp, beta) holds a measurement.
inline constexpr std::uint16_t kValidBitsMask = (1u << model::kOutputSize) - 1u;

/// Gateway -> core: one sample of every sensor.
struct SensorPacket {
  std::uint32_t sequence = 0;
  std::uint64_t timestamp_ns = 0;  ///< Sender's monotonic clock.
  /// In furrow::model's output order: x^t, y^t, x^i, y^i (m, local east/north), v (m/s),
  /// delta^t, delta^i (rad), HP (%), beta (rad).
  double outputs[model::kOutputSize] = {};
  FixQuality tractor_fix = FixQuality::none;
  FixQuality trailer_fix = FixQuality::none;
  std::uint16_t valid_bits = 0;
  std::uint64_t session = 0;       ///< v2: the gateway's session nonce (v1: 0).
  std::uint64_t peer_session = 0;  ///< v2: the core's session the gateway last heard (0: none).

  bool valid(int output) const noexcept { return ((valid_bits >> output) & 1u) != 0; }
};

/// Core -> gateway: actuator set points.
struct CommandPacket {
  std::uint32_t sequence = 0;
  std::uint64_t timestamp_ns = 0;  ///< Sender's monotonic clock.
  double delta_t_rad = 0.0;
  double delta_i_rad = 0.0;
  double hp_pct = 0.0;
  WireCommandMode mode = WireCommandMode::run;
  std::uint32_t sensor_sequence_echo = 0;  ///< Sequence of the last sensor packet used.
  std::uint64_t session = 0;               ///< v2: the core's session nonce (v1: 0).
  std::uint64_t peer_session = 0;          ///< v2: the gateway's session it answers (0: none).
};

}  // namespace furrow::udp
