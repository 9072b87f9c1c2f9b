// Fuzz target for the four wire decoders (v1 decode_sensor / decode_command, v2
// decode_sensor_v2 / decode_command_v2 under a fixed key): any byte sequence decodes without
// crashing or reading out of bounds, and a packet that decodes re-encodes to exactly the same
// bytes.
//
// Built with -fsanitize=fuzzer when the compiler supports it (docs/wire-protocol.md says how
// to run it); otherwise built with FURROW_FUZZ_REPLAY, whose main() replays the seed corpus
// in the directories or files given on its command line, as a normal ctest.
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>

#include "furrow/udp/authenticated_codec.hpp"
#include "furrow/udp/codec.hpp"

namespace {

void require(bool condition) {
  if (!condition) __builtin_trap();
}

/// The seed corpus's v2 packets are signed with this key: bytes 0, 1, ..., 31.
const furrow::udp::LinkKey& fuzz_key() {
  static const furrow::udp::LinkKey key = [] {
    std::array<std::uint8_t, furrow::udp::kLinkKeySize> bytes{};
    for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<std::uint8_t>(i);
    return furrow::udp::LinkKey(bytes);
  }();
  return key;
}

/// `reencode(packet, buffer)` is the decoder's encoder.
template <class Packet, class Reencode>
void check_reencodes(const furrow::udp::Decoded<Packet>& decoded,
                     std::span<const std::uint8_t> input, Reencode reencode) {
  if (!decoded.ok()) {
    require(!decoded.message.empty());
    return;
  }
  std::array<std::uint8_t, furrow::udp::kMaxDatagramSize> buffer{};
  const furrow::udp::Encoded encoded = reencode(decoded.packet, buffer);
  require(encoded.ok());
  require(encoded.size == input.size());
  require(std::memcmp(buffer.data(), input.data(), input.size()) == 0);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace udp = furrow::udp;
  const std::span<const std::uint8_t> input(data, size);
  auto v1 = [](const auto& packet, std::span<std::uint8_t> buffer) {
    return udp::encode(packet, buffer);
  };
  auto v2 = [](const auto& packet, std::span<std::uint8_t> buffer) {
    return udp::encode_v2(packet, fuzz_key(), buffer);
  };
  check_reencodes(udp::decode_sensor(input), input, v1);
  check_reencodes(udp::decode_command(input), input, v1);
  check_reencodes(udp::decode_sensor_v2(input, fuzz_key()), input, v2);
  check_reencodes(udp::decode_command_v2(input, fuzz_key()), input, v2);
  return 0;
}

#ifdef FURROW_FUZZ_REPLAY
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <vector>

int main(int argc, char** argv) {
  std::vector<std::filesystem::path> files;
  for (int i = 1; i < argc; ++i) {
    const std::filesystem::path path(argv[i]);
    if (std::filesystem::is_directory(path)) {
      for (const auto& entry : std::filesystem::directory_iterator(path)) {
        if (entry.is_regular_file()) files.push_back(entry.path());
      }
    } else {
      files.push_back(path);
    }
  }
  if (files.empty()) {
    std::cerr << "usage: fuzz_decode CORPUS_DIR_OR_FILE...  (no input files found)\n";
    return 2;
  }
  for (const auto& file : files) {
    std::ifstream stream(file, std::ios::binary);
    const std::vector<char> bytes((std::istreambuf_iterator<char>(stream)),
                                  std::istreambuf_iterator<char>());
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  }
  std::cout << "replayed " << files.size() << " inputs\n";
  return 0;
}
#endif
