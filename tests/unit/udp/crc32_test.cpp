// CRC-32 (IEEE 802.3, reflected): the standard check value and the properties the trailer
// relies on.
#include "furrow/udp/crc32.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <string_view>

namespace furrow::udp {
namespace {

std::span<const std::uint8_t> bytes_of(std::string_view text) {
  return {reinterpret_cast<const std::uint8_t*>(text.data()), text.size()};
}

TEST(Crc32, GivesTheStandardCheckValueFor123456789) {
  EXPECT_EQ(crc32(bytes_of("123456789")), 0xCBF43926u);
}

TEST(Crc32, IsComputedAtCompileTime) {
  constexpr std::array<std::uint8_t, 9> digits = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  static_assert(crc32(digits) == 0xCBF43926u);
  static_assert(detail::kCrc32Table[1] == 0x77073096u);  // First non-trivial table entry.
  static_assert(detail::kCrc32Table[255] == 0x2D02EF8Du);
}

TEST(Crc32, OfNothingIsZeroAndOfOneZeroByteIsKnown) {
  EXPECT_EQ(crc32({}), 0x00000000u);
  const std::array<std::uint8_t, 1> zero = {0};
  EXPECT_EQ(crc32(zero), 0xD202EF8Du);
}

TEST(Crc32, DetectsEverySingleBitFlipOfAPacketSizedMessage) {
  std::array<std::uint8_t, 100> message{};
  for (std::size_t i = 0; i < message.size(); ++i) message[i] = static_cast<std::uint8_t>(i * 37);
  const std::uint32_t reference = crc32(message);
  for (std::size_t i = 0; i < message.size(); ++i) {
    for (int bit = 0; bit < 8; ++bit) {
      message[i] ^= static_cast<std::uint8_t>(1u << bit);
      EXPECT_NE(crc32(message), reference) << "byte " << i << " bit " << bit;
      message[i] ^= static_cast<std::uint8_t>(1u << bit);
    }
  }
}

}  // namespace
}  // namespace furrow::udp
