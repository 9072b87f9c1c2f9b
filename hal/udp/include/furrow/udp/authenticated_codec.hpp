#pragma once
// Wire protocol version 2 (docs/wire-protocol.md): the v1 payloads in a 40-byte header that
// adds the sender's session nonce and the echo of its peer's, closed by a 32-byte MAC
// (libsodium crypto_auth, HMAC-SHA-512-256) over header and payload. Pure functions of the
// bytes and the key: nothing allocates, nothing throws, decoding reads only inside the span
// and checks the MAC (in constant time) before it looks at any payload field.

#include <cstdint>
#include <span>

#include "furrow/udp/codec.hpp"
#include "furrow/udp/link_key.hpp"

namespace furrow::udp {

/// Values whose valid bit is set must be finite.
Encoded encode_v2(const SensorPacket& packet, const LinkKey& key,
                  std::span<std::uint8_t> buffer) noexcept;
/// All values must be finite; mode run, safe_stop or hello.
Encoded encode_v2(const CommandPacket& packet, const LinkKey& key,
                  std::span<std::uint8_t> buffer) noexcept;

Decoded<SensorPacket> decode_sensor_v2(std::span<const std::uint8_t> datagram,
                                       const LinkKey& key) noexcept;
Decoded<CommandPacket> decode_command_v2(std::span<const std::uint8_t> datagram,
                                         const LinkKey& key) noexcept;

}  // namespace furrow::udp
