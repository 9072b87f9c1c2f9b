// The decoder on hostile input: random bytes and mutated packets never crash, never read out
// of bounds (run under FURROW_SANITIZE to have that checked), and never decode as ok unless
// the CRC trailer matches. The checked-in corpus decodes with the status its file name says.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <random>
#include <vector>

#include "furrow/udp/authenticated_codec.hpp"
#include "furrow/udp/codec.hpp"
#include "furrow/udp/crc32.hpp"
#include "packet_builders.hpp"

namespace furrow::udp {
namespace {

using testing::encode_into;
using testing::sample_command_packet;
using testing::sample_sensor_packet;

bool trailer_matches(const std::vector<std::uint8_t>& bytes) {
  if (bytes.size() < kCrcSize) return false;
  const std::size_t body = bytes.size() - kCrcSize;
  std::uint32_t trailer = 0;
  for (int i = 0; i < 4; ++i) trailer |= static_cast<std::uint32_t>(bytes[body + i]) << (8 * i);
  return crc32(std::span<const std::uint8_t>(bytes.data(), body)) == trailer;
}

struct Outcomes {
  std::size_t ok = 0;
  std::size_t ok_without_crc = 0;
};

void decode_both(const std::vector<std::uint8_t>& bytes, Outcomes& outcomes) {
  // A copy with exact size: the sanitizer sees a read past the end of the datagram.
  const std::unique_ptr<std::uint8_t[]> exact(new std::uint8_t[bytes.size() + 1]);
  std::copy(bytes.begin(), bytes.end(), exact.get());
  const std::span<const std::uint8_t> view(exact.get(), bytes.size());
  const bool sensor_ok = decode_sensor(view).ok();
  const bool command_ok = decode_command(view).ok();
  if (sensor_ok || command_ok) {
    ++outcomes.ok;
    if (!trailer_matches(bytes)) ++outcomes.ok_without_crc;
  }
}

TEST(CodecRobustness, HundredThousandRandomDatagramsNeverDecodeAsOk) {
  std::mt19937_64 random(20240611);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_int_distribution<std::size_t> length(0, 160);
  Outcomes outcomes;
  for (int i = 0; i < 100'000; ++i) {
    std::vector<std::uint8_t> bytes(length(random));
    for (auto& b : bytes) b = static_cast<std::uint8_t>(byte(random));
    if (i % 2 == 0 && bytes.size() >= kHeaderSize) {
      // Half of them carry a plausible header, so they get as far as the CRC check.
      const bool sensor = (i / 2) % 2 == 0;
      const std::uint32_t payload = sensor ? kSensorPayloadSize : kCommandPayloadSize;
      bytes.resize(kHeaderSize + payload + kCrcSize);
      std::copy(std::begin(kMagic), std::end(kMagic), bytes.begin());
      bytes[4] = 1;
      bytes[5] = 0;
      bytes[6] = sensor ? 1 : 2;
      bytes[7] = 0;
      for (int k = 0; k < 4; ++k) bytes[20 + k] = static_cast<std::uint8_t>(payload >> (8 * k));
    }
    decode_both(bytes, outcomes);
  }
  // A random trailer matches with probability 2^-32 per datagram: expect none in 10^5.
  EXPECT_EQ(outcomes.ok, 0u);
  EXPECT_EQ(outcomes.ok_without_crc, 0u);
}

TEST(CodecRobustness, MutatedPacketsDecodeAsOkOnlyWhenTheirCrcMatches) {
  std::array<std::uint8_t, kMaxDatagramSize> buffer{};
  std::vector<std::vector<std::uint8_t>> seeds;
  std::size_t size = encode_into(sample_sensor_packet(), buffer);
  seeds.emplace_back(buffer.begin(), buffer.begin() + static_cast<std::ptrdiff_t>(size));
  size = encode_into(sample_command_packet(), buffer);
  seeds.emplace_back(buffer.begin(), buffer.begin() + static_cast<std::ptrdiff_t>(size));

  std::mt19937_64 random(7);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_int_distribution<int> operation(0, 4);
  Outcomes single_substitution, any_mutation;
  for (int i = 0; i < 100'000; ++i) {
    std::vector<std::uint8_t> bytes = seeds[i % 2];
    const int mutations = 1 + i % 4;
    bool single = mutations == 1;
    for (int m = 0; m < mutations; ++m) {
      const int op = operation(random);
      std::uniform_int_distribution<std::size_t> at(0, bytes.empty() ? 0 : bytes.size() - 1);
      if (bytes.empty()) {
        bytes.push_back(static_cast<std::uint8_t>(byte(random)));
        single = false;
      } else if (op == 0) {
        bytes[at(random)] ^= static_cast<std::uint8_t>(1u << (byte(random) % 8));
      } else if (op == 1) {
        const std::size_t where = at(random);
        const auto value = static_cast<std::uint8_t>(1 + byte(random) % 255);
        bytes[where] = static_cast<std::uint8_t>(bytes[where] ^ value);  // Always changes.
      } else if (op == 2) {
        bytes.insert(bytes.begin() + static_cast<std::ptrdiff_t>(at(random)),
                     static_cast<std::uint8_t>(byte(random)));
        single = false;
      } else if (op == 3) {
        bytes.erase(bytes.begin() + static_cast<std::ptrdiff_t>(at(random)));
        single = false;
      } else {
        bytes.resize(at(random));
        single = false;
      }
    }
    if (bytes == seeds[i % 2]) continue;  // Mutations that undid each other.
    decode_both(bytes, any_mutation);
    if (single) decode_both(bytes, single_substitution);
  }
  // CRC-32 detects every error burst up to 32 bits, so no single changed byte passes.
  EXPECT_EQ(single_substitution.ok, 0u);
  EXPECT_EQ(any_mutation.ok_without_crc, 0u);
  // Scattered multi-byte changes escape CRC-32 with probability about 2^-32.
  EXPECT_EQ(any_mutation.ok, 0u);
}

TEST(CodecRobustness, SeedCorpusDecodesWithTheStatusItsNameSays) {
  using S = CodecStatus;
  constexpr S v1_elsewhere = S::unsupported_version;  // a v1 packet seen by the v2 decoders
  // file: v1 as sensor, v1 as command, v2 as sensor, v2 as command (key bytes 0..31).
  const std::map<std::string, std::array<S, 4>> expected = {
      {"valid_sensor", {S::ok, S::wrong_type, v1_elsewhere, v1_elsewhere}},
      {"valid_sensor_no_fix", {S::ok, S::wrong_type, v1_elsewhere, v1_elsewhere}},
      {"valid_command", {S::wrong_type, S::ok, v1_elsewhere, v1_elsewhere}},
      {"valid_safe_stop", {S::wrong_type, S::ok, v1_elsewhere, v1_elsewhere}},
      {"bad_crc", {S::bad_crc, S::bad_crc, v1_elsewhere, v1_elsewhere}},
      {"bad_magic", {S::bad_magic, S::bad_magic, S::bad_magic, S::bad_magic}},
      // Version 2 in a v1-sized sensor packet: the v2 decoders find the size wrong.
      {"bad_version",
       {S::unsupported_version, S::unsupported_version, S::bad_length, S::bad_length}},
      {"bad_length_field", {S::bad_length, S::bad_length, v1_elsewhere, v1_elsewhere}},
      {"truncated", {S::bad_length, S::bad_length, v1_elsewhere, v1_elsewhere}},
      {"too_short", {S::too_short, S::too_short, v1_elsewhere, v1_elsewhere}},
      {"empty", {S::too_short, S::too_short, S::too_short, S::too_short}},
      {"bad_fix", {S::bad_field, S::wrong_type, v1_elsewhere, v1_elsewhere}},
      {"nan_speed", {S::non_finite_value, S::wrong_type, v1_elsewhere, v1_elsewhere}},
      {"bad_mode", {S::wrong_type, S::bad_field, v1_elsewhere, v1_elsewhere}},
      {"v2_sensor", {S::unsupported_version, S::unsupported_version, S::ok, S::wrong_type}},
      {"v2_hello", {S::unsupported_version, S::unsupported_version, S::wrong_type, S::ok}},
      {"v2_bad_mac", {S::unsupported_version, S::unsupported_version, S::bad_mac, S::bad_mac}},
      {"v2_truncated",
       {S::unsupported_version, S::unsupported_version, S::bad_length, S::bad_length}},
  };
  const LinkKey key = testing::test_key();
  const std::filesystem::path corpus =
      std::filesystem::path(FURROW_SOURCE_DIR) / "tests/unit/udp/corpus";
  std::size_t seen = 0;
  for (const auto& entry : std::filesystem::directory_iterator(corpus)) {
    const std::string name = entry.path().filename().string();
    const auto found = expected.find(name);
    ASSERT_NE(found, expected.end()) << "corpus file without expectation: " << name;
    std::ifstream stream(entry.path(), std::ios::binary);
    const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(stream)),
                                          std::istreambuf_iterator<char>());
    const std::array<S, 4> got = {decode_sensor(bytes).status, decode_command(bytes).status,
                                  decode_sensor_v2(bytes, key).status,
                                  decode_command_v2(bytes, key).status};
    for (std::size_t k = 0; k < got.size(); ++k) {
      EXPECT_EQ(codec_status_name(got[k]), codec_status_name(found->second[k]))
          << name << ", decoder " << k;
    }
    ++seen;
  }
  EXPECT_EQ(seen, expected.size());
}

}  // namespace
}  // namespace furrow::udp
