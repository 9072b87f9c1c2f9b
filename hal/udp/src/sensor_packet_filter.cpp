#include "furrow/udp/sensor_packet_filter.hpp"

namespace furrow::udp {

void SensorPacketFilter::reset() noexcept {
  has_newest_ = false;
  newest_sequence_ = 0;
  newest_timestamp_ns_ = 0;
  seen_window_ = 0;
}

bool SensorPacketFilter::older_than_stale_window(std::uint64_t timestamp_ns) const noexcept {
  return timestamp_ns < newest_timestamp_ns_ &&
         newest_timestamp_ns_ - timestamp_ns > static_cast<std::uint64_t>(stale_after_ns_);
}

PacketVerdict SensorPacketFilter::classify(std::uint32_t sequence,
                                           std::uint64_t timestamp_ns) noexcept {
  if (!has_newest_) {
    has_newest_ = true;
    newest_sequence_ = sequence;
    newest_timestamp_ns_ = timestamp_ns;
    seen_window_ = 1;
    return PacketVerdict::accepted;
  }
  // Two's-complement difference: correct across the 2^32 wrap for gaps below 2^31.
  const auto ahead = static_cast<std::int32_t>(sequence - newest_sequence_);
  if (ahead == 0) return PacketVerdict::duplicate;
  if (ahead > 0) {
    if (older_than_stale_window(timestamp_ns)) return PacketVerdict::stale;
    seen_window_ = ahead >= 64 ? 0 : seen_window_ << ahead;
    seen_window_ |= 1;
    newest_sequence_ = sequence;
    newest_timestamp_ns_ =
        timestamp_ns > newest_timestamp_ns_ ? timestamp_ns : newest_timestamp_ns_;
    return PacketVerdict::accepted;
  }
  const std::int64_t behind = -static_cast<std::int64_t>(ahead);
  const bool remembered = behind < 64;
  if (remembered && ((seen_window_ >> behind) & 1u) != 0) return PacketVerdict::duplicate;
  if (remembered) seen_window_ |= std::uint64_t{1} << behind;
  if (older_than_stale_window(timestamp_ns)) return PacketVerdict::stale;
  return PacketVerdict::out_of_order;
}

}  // namespace furrow::udp
