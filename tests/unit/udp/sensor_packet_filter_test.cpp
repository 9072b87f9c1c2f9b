// The sensor packet filter: newest wins, re-deliveries are duplicates, late packets are out of
// order or stale, and sequence numbers wrap.
#include "furrow/udp/sensor_packet_filter.hpp"

#include <gtest/gtest.h>

namespace furrow::udp {
namespace {

constexpr std::int64_t kHalfSecondNs = 500'000'000;
constexpr std::uint64_t kMs = 1'000'000;

TEST(SensorPacketFilter, AcceptsTheFirstPacketAndEveryNewerOne) {
  SensorPacketFilter filter(kHalfSecondNs);
  EXPECT_EQ(filter.classify(10, 1000 * kMs), PacketVerdict::accepted);
  EXPECT_EQ(filter.classify(11, 1200 * kMs), PacketVerdict::accepted);
  EXPECT_EQ(filter.classify(20, 3000 * kMs), PacketVerdict::accepted);  // a gap is fine
  EXPECT_EQ(filter.newest_sequence(), 20u);
}

TEST(SensorPacketFilter, TellsDuplicatesFromLateArrivals) {
  SensorPacketFilter filter(kHalfSecondNs);
  ASSERT_EQ(filter.classify(1, 1000 * kMs), PacketVerdict::accepted);
  ASSERT_EQ(filter.classify(3, 1400 * kMs), PacketVerdict::accepted);
  EXPECT_EQ(filter.classify(3, 1400 * kMs), PacketVerdict::duplicate);
  EXPECT_EQ(filter.classify(1, 1000 * kMs), PacketVerdict::duplicate);
  EXPECT_EQ(filter.classify(2, 1200 * kMs), PacketVerdict::out_of_order);
  EXPECT_EQ(filter.classify(2, 1200 * kMs), PacketVerdict::duplicate);  // now it was seen
  EXPECT_EQ(filter.newest_sequence(), 3u);
}

TEST(SensorPacketFilter, CallsStaleWhatIsOlderThanTheNewestByMoreThanTheWindow) {
  SensorPacketFilter filter(kHalfSecondNs);
  ASSERT_EQ(filter.classify(100, 2000 * kMs), PacketVerdict::accepted);
  EXPECT_EQ(filter.classify(99, 1500 * kMs), PacketVerdict::out_of_order);  // exactly 0.5 s
  EXPECT_EQ(filter.classify(98, 1499 * kMs), PacketVerdict::stale);
  EXPECT_EQ(filter.classify(101, 1400 * kMs), PacketVerdict::stale);  // newer number, old time
  EXPECT_EQ(filter.classify(5, 100 * kMs), PacketVerdict::stale);     // beyond the window
  EXPECT_EQ(filter.classify(5, 1900 * kMs), PacketVerdict::out_of_order);
  EXPECT_EQ(filter.newest_sequence(), 100u);
}

TEST(SensorPacketFilter, ComparesSequencesAcrossTheWrap) {
  SensorPacketFilter filter(kHalfSecondNs);
  ASSERT_EQ(filter.classify(0xFFFFFFFEu, 1000 * kMs), PacketVerdict::accepted);
  EXPECT_EQ(filter.classify(0xFFFFFFFFu, 1200 * kMs), PacketVerdict::accepted);
  EXPECT_EQ(filter.classify(0u, 1400 * kMs), PacketVerdict::accepted);
  EXPECT_EQ(filter.classify(1u, 1600 * kMs), PacketVerdict::accepted);
  EXPECT_EQ(filter.classify(0xFFFFFFFFu, 1200 * kMs), PacketVerdict::duplicate);
  EXPECT_EQ(filter.newest_sequence(), 1u);
}

TEST(SensorPacketFilter, ForgetsSeenSequencesAfterAJumpLongerThanItsMemory) {
  SensorPacketFilter filter(10 * kHalfSecondNs);
  ASSERT_EQ(filter.classify(1, 1000 * kMs), PacketVerdict::accepted);
  ASSERT_EQ(filter.classify(100, 1100 * kMs), PacketVerdict::accepted);
  // 99 behind is outside the 64-sequence memory: not known as seen, and recent enough.
  EXPECT_EQ(filter.classify(1, 1000 * kMs), PacketVerdict::out_of_order);
  filter.reset();
  EXPECT_FALSE(filter.has_newest());
  EXPECT_EQ(filter.classify(1, 1000 * kMs), PacketVerdict::accepted);
}

}  // namespace
}  // namespace furrow::udp
