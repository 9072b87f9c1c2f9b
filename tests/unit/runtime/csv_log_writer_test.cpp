// The run log: one whole row per commit, or none; never written through a symlink.

#include "furrow/runtime/csv_log_writer.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "run_directory.hpp"
#include "scratch_directory.hpp"

namespace furrow::runtime {
namespace {

namespace fs = std::filesystem;
using furrow::testing::fresh_directory;
using furrow::testing::text_of;

std::vector<LogColumn> two_columns() {
  return {{"t", ColumnKind::real}, {"segment", ColumnKind::text}};
}

TEST(CsvLogWriter, WritesTheHeaderThenOneLinePerCommitWithNaNAsAnEmptyCell) {
  const fs::path path = fresh_directory("csv-log-rows") / "log.csv";
  CsvLogWriter log;
  ASSERT_TRUE(log.open(path, two_columns()));
  log.set(0, 0.25);
  log.set_text(1, "curve");
  ASSERT_TRUE(log.commit());
  ASSERT_TRUE(log.commit());  // Everything cleared: an empty number and an empty text.
  EXPECT_EQ(text_of(path), "t,segment\n0.25,curve\n,\n");
}

TEST(CsvLogWriter, RefusesASymlinkAtItsPathAndLeavesTheTargetAlone) {
  const fs::path directory = fresh_directory("csv-log-symlink");
  std::ofstream(directory / "victim") << "precious";
  fs::create_symlink(directory / "victim", directory / "log.csv");
  CsvLogWriter log;
  const Status opened = log.open(directory / "log.csv", two_columns());
  EXPECT_FALSE(opened);
  EXPECT_NE(opened.message().find("cannot create log file"), std::string::npos) << opened.message();
  EXPECT_EQ(text_of(directory / "victim"), "precious");
}

TEST(CsvLogWriter, EmptiesAnOldFileItIsGiven) {
  const fs::path path = fresh_directory("csv-log-old") / "log.csv";
  std::ofstream(path) << "old,contents\nmore\n";
  CsvLogWriter log;
  ASSERT_TRUE(log.open(path, two_columns()));
  EXPECT_EQ(text_of(path), "t,segment\n");
}

/// The file size limit makes write(2) fail part-way, as a full disk does.
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    previous_handler_ = ::signal(SIGXFSZ, SIG_IGN);
    ::getrlimit(RLIMIT_FSIZE, &previous_);
    rlimit limited = previous_;
    limited.rlim_cur = bytes;
    ::setrlimit(RLIMIT_FSIZE, &limited);
  }
  ~FileSizeLimit() {
    ::setrlimit(RLIMIT_FSIZE, &previous_);
    ::signal(SIGXFSZ, previous_handler_);
  }

 private:
  rlimit previous_{};
  sighandler_t previous_handler_ = nullptr;
};

TEST(CsvLogWriter, ARowTheDiskTakesOnlyInPartIsCutOffAgain) {
  const fs::path path = fresh_directory("csv-log-full") / "log.csv";
  CsvLogWriter log;
  ASSERT_TRUE(log.open(path, two_columns()));  // "t,segment\n": 10 bytes.
  std::size_t committed = 0;
  {
    const FileSizeLimit limit(10 + 2 * 13 + 7);  // Two rows of 13 bytes and 7 of a third.
    for (int row = 0; row < 5; ++row) {
      log.set(0, 0.5);
      log.set_text(1, "straight");
      if (!log.commit()) break;
      ++committed;
    }
  }
  EXPECT_EQ(committed, 2u);
  EXPECT_EQ(text_of(path), "t,segment\n0.5,straight\n0.5,straight\n")
      << "the third row's 7 bytes must be gone";
}

TEST(CsvLogWriter, KeepsTheDiskSpaceReservedForItsEmptyFile) {
  const fs::path directory = fresh_directory("csv-log-reserve");
  RunDirectoryError error;
  const auto run = RunDirectory::prepare({directory / "run", false, false}, error);
  ASSERT_TRUE(run);
  ASSERT_TRUE(run->create_reserved("log.csv", 1 << 20));
  CsvLogWriter log;
  ASSERT_TRUE(log.open(run->file("log.csv"), two_columns()));
  EXPECT_EQ(fs::file_size(run->file("log.csv")), 10u);
  // Blocks of 512 bytes: the megabyte is still allocated (where the file system supports it).
  struct stat info {};
  ASSERT_EQ(::stat(run->file("log.csv").c_str(), &info), 0);
  if (info.st_blocks == 0) GTEST_SKIP() << "this file system does not reserve space";
  EXPECT_GE(info.st_blocks * 512, 1 << 20);
}

}  // namespace
}  // namespace furrow::runtime
