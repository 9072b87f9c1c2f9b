// A run's output directory: fresh or refused, never written through a symlink, its files
// written whole or not at all.

#include "run_directory.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "furrow/runtime/cli.hpp"
#include "scratch_directory.hpp"

namespace furrow::runtime {
namespace {

namespace fs = std::filesystem;
using furrow::testing::fresh_directory;
using furrow::testing::text_of;

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream(path) << text;
}

TEST(RunDirectory, AnEmptyOrAbsentDirectoryIsTakenAsIs) {
  const fs::path root = fresh_directory("run-directory-absent");
  RunDirectoryError error;
  const auto made = RunDirectory::prepare({root / "a" / "b", false, false}, error);
  ASSERT_TRUE(made) << error.message;
  EXPECT_EQ(made->path(), root / "a" / "b");
  EXPECT_TRUE(fs::is_directory(root / "a" / "b"));
}

TEST(RunDirectory, ANonEmptyDirectoryIsRefusedWithoutForce) {
  const fs::path root = fresh_directory("run-directory-used");
  write_text(root / "summary.json", "{\"outcome\": \"completed\"}");
  RunDirectoryError error;
  EXPECT_FALSE(RunDirectory::prepare({root, false, false}, error));
  EXPECT_EQ(error.exit_code, kExitUsage);
  EXPECT_EQ(error.message, root.string() +
                               ": output directory exists and is not empty (--force replaces a "
                               "previous run's files in it)");
  EXPECT_TRUE(fs::exists(root / "summary.json"));
}

TEST(RunDirectory, ForceRemovesThePreviousRunsFilesAndNothingElse) {
  const fs::path root = fresh_directory("run-directory-force");
  for (const char* name : {"summary.json", "log.csv", "config.toml", "notes.txt"}) {
    write_text(root / name, "old");
  }
  RunDirectoryError error;
  ASSERT_TRUE(RunDirectory::prepare({root, false, true}, error)) << error.message;
  EXPECT_FALSE(fs::exists(root / "summary.json"));
  EXPECT_FALSE(fs::exists(root / "log.csv"));
  EXPECT_FALSE(fs::exists(root / "config.toml"));
  EXPECT_EQ(text_of(root / "notes.txt"), "old");
}

TEST(RunDirectory, ADefaultDirectoryInUseGivesWayToTheFirstFreeSibling) {
  const fs::path root = fresh_directory("run-directory-default");
  fs::create_directories(root / "run");
  write_text(root / "run" / "log.csv", "old");
  fs::create_directories(root / "run-2");
  write_text(root / "run-2" / "log.csv", "old");
  RunDirectoryError error;
  const auto made = RunDirectory::prepare({root / "run", true, false}, error);
  ASSERT_TRUE(made) << error.message;
  EXPECT_EQ(made->path(), root / "run-3");
  EXPECT_EQ(text_of(root / "run" / "log.csv"), "old");
}

TEST(RunDirectory, ASymlinkAsTheDirectoryIsRefused) {
  const fs::path root = fresh_directory("run-directory-link_dir");
  fs::create_directories(root / "target");
  fs::create_directory_symlink(root / "target", root / "link");
  RunDirectoryError error;
  EXPECT_FALSE(RunDirectory::prepare({root / "link", false, true}, error));
  EXPECT_EQ(error.exit_code, kExitUsage);
  EXPECT_NE(error.message.find("is a symbolic link"), std::string::npos) << error.message;
}

TEST(RunDirectory, ADirectoryThatCannotBeMadeIsARuntimeFault) {
  const fs::path root = fresh_directory("run-directory-unmakeable");
  write_text(root / "file", "x");
  RunDirectoryError error;
  EXPECT_FALSE(RunDirectory::prepare({root / "file" / "sub", false, false}, error));
  EXPECT_EQ(error.exit_code, kExitRuntimeFault);
  EXPECT_NE(error.message.find("cannot create output directory"), std::string::npos)
      << error.message;
}

TEST(RunDirectory, AFilePlantedAsASymlinkIsNeverFollowed) {
  const fs::path root = fresh_directory("run-directory-planted");
  RunDirectoryError error;
  const auto made = RunDirectory::prepare({root / "run", false, false}, error);
  ASSERT_TRUE(made);
  write_text(root / "victim", "precious");
  fs::create_symlink(root / "victim", root / "run" / "log.csv");
  EXPECT_FALSE(made->create_reserved("log.csv", 4096));
  fs::create_symlink(root / "victim", root / "run" / "summary.json.tmp");
  EXPECT_FALSE(write_file_atomically(root / "run" / "summary.json", "{}"));
  EXPECT_EQ(text_of(root / "victim"), "precious");
  EXPECT_FALSE(fs::exists(root / "run" / "summary.json"));
}

TEST(RunDirectory, AReservedFileStaysEmptyAndAnAtomicWriteReplacesItWhole) {
  const fs::path root = fresh_directory("run-directory-reserved");
  RunDirectoryError error;
  const auto made = RunDirectory::prepare({root / "run", false, false}, error);
  ASSERT_TRUE(made);
  ASSERT_TRUE(made->create_reserved("summary.json.tmp", 65536));
  EXPECT_EQ(fs::file_size(made->file("summary.json.tmp")), 0u);
  ASSERT_TRUE(write_file_atomically(made->file("summary.json"), "{\"ok\": true}\n"));
  EXPECT_EQ(text_of(made->file("summary.json")), "{\"ok\": true}\n");
  EXPECT_FALSE(fs::exists(made->file("summary.json.tmp")));
  ASSERT_TRUE(made->free_bytes());
  EXPECT_GT(*made->free_bytes(), 0u);
}

TEST(RunDirectory, ByteCountsReadAsAUserWould) {
  EXPECT_EQ(byte_count_text(512), "512 B");
  EXPECT_EQ(byte_count_text(2'500'000), "2.5 MB");
  EXPECT_EQ(byte_count_text(80'000'000'000ull), "80.0 GB");
}

}  // namespace
}  // namespace furrow::runtime
