// `furrow run` loses nothing and clobbers nothing: a used --out is refused without --force, a
// rerun never leaves an old completion mark beside a new log, a full disk ends the run with
// whole rows and a summary, a log too big for the disk is refused before the first command,
// and SIGINT while a driver waits for its vehicle still ends with a summary (exit code 7).

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "process.hpp"

namespace furrow::testing {
namespace {

namespace fs = std::filesystem;

constexpr const char* kConfig = "configs/ekf_pure_pursuit.toml";

std::string short_run() {
  return "run.duration_s=2";
}

std::size_t line_count(const std::string& text) {
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

TEST(FurrowRunOutputs, AUsedOutDirectoryIsRefusedWithExitCode2AndLeftAlone) {
  const std::string directory = temporary_directory("used_out");
  std::ofstream(directory + "/notes.txt") << "keep me";
  const ProcessResult result =
      run_furrow({"run", kConfig, "--out", directory, "--quiet", "--set", short_run()});
  EXPECT_EQ(result.exit_code, 2) << result.err;
  EXPECT_EQ(result.err, "furrow: " + directory +
                            ": output directory exists and is not empty (--force replaces a "
                            "previous run's files in it)\n");
  EXPECT_FALSE(fs::exists(directory + "/log.csv"));
  EXPECT_EQ(read_file(directory + "/notes.txt"), "keep me");
}

TEST(FurrowRunOutputs, ForceReplacesThePreviousRunAndKeepsOtherFiles) {
  const std::string directory = temporary_directory("force_out");
  ASSERT_EQ(
      run_furrow({"run", kConfig, "--out", directory, "--quiet", "--set", short_run()}).exit_code,
      0);
  std::ofstream(directory + "/notes.txt") << "keep me";
  const ProcessResult again = run_furrow(
      {"run", kConfig, "--out", directory, "--force", "--quiet", "--set", "run.duration_s=1"});
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(line_count(read_file(directory + "/log.csv")), 1u + 6u);  // Header, t = 0 .. 1 s.
  EXPECT_NE(read_file(directory + "/config.toml").find("duration_s = 1"), std::string::npos);
  EXPECT_EQ(json_number(read_file(directory + "/summary.json"), {"ticks"}), 6.0);
  EXPECT_EQ(read_file(directory + "/notes.txt"), "keep me");
  EXPECT_FALSE(fs::exists(directory + "/summary.json.tmp"));
}

TEST(FurrowRunOutputs, ASymlinkedLogIsReplacedNotFollowed) {
  const std::string directory = temporary_directory("symlink_log");
  const std::string victim = temporary_directory("symlink_victim") + "/victim.txt";
  std::ofstream(victim) << "precious";
  fs::create_symlink(victim, directory + "/log.csv");
  const ProcessResult result =
      run_furrow({"run", kConfig, "--out", directory, "--force", "--quiet", "--set", short_run()});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(read_file(victim), "precious");
  EXPECT_FALSE(fs::is_symlink(directory + "/log.csv"));
  EXPECT_EQ(line_count(read_file(directory + "/log.csv")), 1u + 11u);
}

TEST(FurrowRunOutputs, AnOutputDirectoryThatCannotBeMadeExitsWith6) {
  const std::string root = temporary_directory("unmakeable_out");
  std::ofstream(root + "/file") << "x";
  const ProcessResult result =
      run_furrow({"run", kConfig, "--out", root + "/file/run", "--quiet", "--set", short_run()});
  EXPECT_EQ(result.exit_code, 6) << result.err;
  EXPECT_NE(result.err.find(root + "/file/run: cannot create output directory: Not a directory"),
            std::string::npos)
      << result.err;
}

TEST(FurrowRunOutputs, ALogTooBigForTheDiskIsRefusedBeforeTheFirstCommand) {
  const std::string directory = temporary_directory("too_big");
  // 0.001 s for a day: 86.4 million ticks of 82 columns, up to 177 GB of log.
  if (fs::space(directory).available > 177'000'000'000ull) {
    GTEST_SKIP() << "this disk has room for the whole log";
  }
  const ProcessResult result = run_furrow({"run", kConfig, "--out", directory, "--quiet", "--set",
                                           "run.period_s=0.001", "--set", "run.duration_s=86400"});
  EXPECT_EQ(result.exit_code, 6) << result.err;
  EXPECT_NE(result.err.find(directory + ": the log of this run may take up to "), std::string::npos)
      << result.err;
  EXPECT_NE(result.err.find(" is free"), std::string::npos) << result.err;
  EXPECT_FALSE(fs::exists(directory + "/log.csv"));
}

TEST(FurrowRunOutputs, AFullDiskEndsTheRunWithWholeRowsASummaryAndExitCode6) {
  const std::string directory = temporary_directory("full_disk");
  // Room for config.toml and the summary, and for about 60 of the 451 log rows.
  const ProcessResult result =
      run_furrow_with_file_limit({"run", kConfig, "--out", directory, "--quiet"}, 60'000);
  EXPECT_EQ(result.exit_code, 6) << result.err;
  const std::string log = read_file(directory + "/log.csv");
  ASSERT_FALSE(log.empty());
  EXPECT_EQ(log.back(), '\n') << "the last line must be whole";
  EXPECT_LT(line_count(log), 451u);
  const std::string summary = read_file(directory + "/summary.json");
  EXPECT_NE(summary.find("\"outcome\": \"fault\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("cannot write " + directory + "/log.csv; safe stop sent"),
            std::string::npos)
      << summary;
  EXPECT_EQ(json_number(summary, {"exit_code"}), 6.0);
  EXPECT_EQ(json_number(summary, {"ticks"}) + 1.0, static_cast<double>(line_count(log)));
}

TEST(FurrowRunOutputs, AConfigCopyThatCannotBeWrittenExitsWith6BeforeAnyCommand) {
  const std::string directory = temporary_directory("config_unwritable");
  const ProcessResult result =
      run_furrow_with_file_limit({"run", kConfig, "--out", directory, "--quiet"}, 512);
  EXPECT_EQ(result.exit_code, 6) << result.err;
  EXPECT_NE(result.err.find(directory + "/config.toml.tmp: cannot write: File too large"),
            std::string::npos)
      << result.err;
  EXPECT_FALSE(fs::exists(directory + "/summary.json"));
}

TEST(FurrowRunOutputs, SigintWhileTheDriverWaitsForTheVehicleEndsWithASummaryAndExitCode7) {
  const std::string directory = temporary_directory("sigint_startup");
  const std::string key = temporary_directory("sigint_startup_key") + "/link.key";
  {
    std::ofstream file(key, std::ios::binary);
    for (int i = 0; i < 32; ++i) file.put(static_cast<char>(i * 7 + 3));
  }
  fs::permissions(key, fs::perms::owner_read | fs::perms::owner_write);
  // Nobody sends on this port: the udp driver waits up to 30 s for its first packet.
  const std::string port = std::to_string(47500 + ::getpid() % 400);
  const ProcessResult result = run_furrow_and_signal(
      {"run", "configs/field_ekf_pure_pursuit.toml", "--out", directory, "--quiet", "--set",
       "hardware.startup_timeout_s=30", "--set", "hardware.bind_port=" + port, "--set",
       "hardware.key_file=\"" + key + "\""},
      1.0, SIGINT);
  EXPECT_EQ(result.exit_code, 7) << result.err;
  const std::string summary = read_file(directory + "/summary.json");
  EXPECT_NE(summary.find("\"outcome\": \"interrupted\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"message\": \"interrupted by signal during start-up: "),
            std::string::npos)
      << summary;
  EXPECT_EQ(json_number(summary, {"ticks"}), 0.0);
  EXPECT_NE(result.err.find("furrow: run ended: interrupted by signal during start-up"),
            std::string::npos)
      << result.err;
}

}  // namespace
}  // namespace furrow::testing
