// Fuzz target for the wire decoder: any byte sequence decodes without crashing or reading out
// of bounds, and a packet that decodes re-encodes to exactly the same bytes.
//
// Built with -fsanitize=fuzzer when the compiler supports it (docs/wire-protocol.md says how
// to run it); otherwise built with FURROW_FUZZ_REPLAY, whose main() replays the seed corpus
// in the directories or files given on its command line, as a normal ctest.
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>

#include "furrow/udp/codec.hpp"

namespace {

void require(bool condition) {
  if (!condition) __builtin_trap();
}

template <class Packet>
void check_reencodes(const furrow::udp::Decoded<Packet>& decoded,
                     std::span<const std::uint8_t> input) {
  if (!decoded.ok()) {
    require(!decoded.message.empty());
    return;
  }
  std::array<std::uint8_t, furrow::udp::kMaxDatagramSize> buffer{};
  const furrow::udp::Encoded encoded = furrow::udp::encode(decoded.packet, buffer);
  require(encoded.ok());
  require(encoded.size == input.size());
  require(std::memcmp(buffer.data(), input.data(), input.size()) == 0);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> input(data, size);
  check_reencodes(furrow::udp::decode_sensor(input), input);
  check_reencodes(furrow::udp::decode_command(input), input);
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
