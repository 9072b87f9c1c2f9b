#pragma once
// Why a datagram from the peer was dropped, as both receivers count it: a size problem is
// named as such (oversized, truncated) rather than hidden among the malformed ones.

#include <cstddef>

#include "furrow/udp/codec.hpp"

namespace furrow::udp {

enum class DatagramFault { oversized, truncated, bad_mac, bad_crc, malformed };

/// `kernel_truncated`: the datagram did not fit the receive buffer (MSG_TRUNC).
/// `packet_size`: the size of the packet the receiver expects.
constexpr DatagramFault fault_of(CodecStatus status, std::size_t size, bool kernel_truncated,
                                 std::size_t packet_size) noexcept {
  // Larger than any packet the receiver takes, whatever it holds: a flood of big datagrams
  // shows as such. Shorter only counts as truncated when the header says it was cut.
  if (kernel_truncated || size > packet_size) return DatagramFault::oversized;
  if (status == CodecStatus::bad_mac) return DatagramFault::bad_mac;
  if (status == CodecStatus::bad_crc) return DatagramFault::bad_crc;
  const bool size_fault = status == CodecStatus::too_short || status == CodecStatus::bad_length;
  if (size_fault && size < packet_size) return DatagramFault::truncated;
  return DatagramFault::malformed;
}

}  // namespace furrow::udp
