#pragma once
// Decides which well-formed sensor packets from the peer are news. The newest accepted packet
// sets the reference; sequence numbers compare modulo 2^32 (so they may wrap), and the
// 64 sequences before the newest are remembered, so a re-delivery is told from a late one.

#include <cstdint>

namespace furrow::udp {

enum class PacketVerdict : std::uint8_t {
  accepted,      ///< Newer than anything seen: the latest sample.
  duplicate,     ///< A sequence already accepted or seen (re-delivery, replay).
  out_of_order,  ///< Older than the newest, never seen, and not stale: arrived late.
  stale,         ///< Sender timestamp older than the newest's by more than stale_after.
};

class SensorPacketFilter {
 public:
  explicit SensorPacketFilter(std::int64_t stale_after_ns = 0) noexcept
      : stale_after_ns_(stale_after_ns) {}

  /// Classifies a packet and, when accepted, makes it the newest.
  PacketVerdict classify(std::uint32_t sequence, std::uint64_t timestamp_ns) noexcept;
  void reset() noexcept;

  bool has_newest() const noexcept { return has_newest_; }
  std::uint32_t newest_sequence() const noexcept { return newest_sequence_; }

 private:
  bool older_than_stale_window(std::uint64_t timestamp_ns) const noexcept;

  std::int64_t stale_after_ns_ = 0;
  bool has_newest_ = false;
  std::uint32_t newest_sequence_ = 0;
  std::uint64_t newest_timestamp_ns_ = 0;
  /// Bit k: sequence newest - k was seen (bit 0 is the newest itself).
  std::uint64_t seen_window_ = 0;
};

}  // namespace furrow::udp
