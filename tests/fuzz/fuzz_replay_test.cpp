// Replays a fuzz target's committed inputs (its seed corpus and every regression input, each
// a crash libFuzzer once found) through the target in the normal suite, so a fixed crash stays
// fixed on any compiler. A broken property aborts the test; it passes when every input runs.
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

std::vector<std::filesystem::path> inputs_in(const std::filesystem::path& directory) {
  std::vector<std::filesystem::path> files;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(directory, ec)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_regular_file() && !name.empty() && name[0] != '.') files.push_back(entry.path());
  }
  return files;
}

std::vector<char> bytes_of(const std::filesystem::path& path) {
  std::ifstream stream(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(stream), std::istreambuf_iterator<char>()};
}

void replay(const std::filesystem::path& directory) {
  for (const auto& file : inputs_in(directory)) {
    SCOPED_TRACE(file.string());
    const std::vector<char> bytes = bytes_of(file);
    EXPECT_EQ(
        LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()),
        0);
  }
}

const std::filesystem::path kFuzzDir = std::filesystem::path(FURROW_SOURCE_DIR) / "tests/fuzz";

TEST(FURROW_FUZZ_SUITE, TheSeedCorpusRunsCleanly) {
  const auto corpus = kFuzzDir / "corpus" / FURROW_FUZZ_TARGET;
  ASSERT_GE(inputs_in(corpus).size(), 3u) << corpus;  // A corpus that went missing fails.
  replay(corpus);
}

TEST(FURROW_FUZZ_SUITE, EveryRegressionInputRunsCleanly) {
  replay(kFuzzDir / "regressions" / FURROW_FUZZ_TARGET);
}

}  // namespace
