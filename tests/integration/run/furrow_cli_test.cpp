// The `furrow` command line as a user meets it: exit codes, messages, check/plugins/describe.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "process.hpp"

namespace furrow::testing {
namespace {

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(FurrowCli, NoArgumentsIsAUsageErrorWithExitCode2) {
  const ProcessResult result = run_furrow({});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_TRUE(contains(result.err, "usage: furrow <command>")) << result.err;
}

TEST(FurrowCli, UnknownCommandIsAUsageError) {
  const ProcessResult result = run_furrow({"frobnicate"});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_TRUE(contains(result.err, "furrow: unknown command 'frobnicate'")) << result.err;
}

TEST(FurrowCli, UnknownOptionIsAUsageError) {
  const ProcessResult result = run_furrow({"run", "configs/ekf_pure_pursuit.toml", "--fast"});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_TRUE(contains(result.err, "furrow: unknown option --fast")) << result.err;
}

TEST(FurrowCli, HelpDocumentsEveryCommandAndTheExitCodes) {
  const ProcessResult result = run_furrow({"--help"});
  EXPECT_EQ(result.exit_code, 0);
  for (const char* part : {"run CONFIG", "check CONFIG", "plugins", "describe PLUGIN", "--set",
                           "exit codes: 0 ok, 2 usage, 3 config, 4 plugin load"}) {
    EXPECT_TRUE(contains(result.out, part)) << part;
  }
}

TEST(FurrowCli, VersionPrintsTheVersionAndTheAbiFingerprint) {
  const ProcessResult result = run_furrow({"--version"});
  EXPECT_EQ(result.exit_code, 0);
  EXPECT_TRUE(contains(result.out, "furrow 0.1.0 (furrow-abi-6;")) << result.out;
}

/// A private 32-byte link key for the field configs (their key_file is made on each machine).
std::string private_key_file() {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("furrow-cli-test-" + std::to_string(::getpid()) + ".key"))
                               .string();
  ::unlink(path.c_str());
  const int descriptor = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0600);
  const std::string bytes(32, 'k');
  EXPECT_EQ(::write(descriptor, bytes.data(), bytes.size()), 32);
  ::close(descriptor);
  return path;
}

TEST(FurrowCli, CheckAcceptsEveryShippedConfiguration) {
  int checked = 0;
  const std::string key_file = private_key_file();
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(FURROW_SOURCE_DIR) + "/configs")) {
    if (entry.path().extension() != ".toml") continue;
    const std::string relative = "configs/" + entry.path().filename().string();
    std::stringstream text;
    text << std::ifstream(entry.path()).rdbuf();
    std::vector<std::string> arguments = {"check", relative};
    if (text.str().find("key_file") != std::string::npos) {
      arguments.insert(arguments.end(), {"--set", "hardware.key_file=\"" + key_file + "\""});
    }
    const ProcessResult result = run_furrow(arguments);
    EXPECT_EQ(result.exit_code, 0) << relative << "\n" << result.err;
    EXPECT_TRUE(contains(result.out, relative + ": ok")) << result.out;
    ++checked;
  }
  EXPECT_GE(checked, 1);
  ::unlink(key_file.c_str());
}

TEST(FurrowCli, MissingConfigFileIsAConfigErrorWithExitCode3) {
  const ProcessResult result = run_furrow({"check", "configs/does_not_exist.toml"});
  EXPECT_EQ(result.exit_code, 3);
  EXPECT_TRUE(contains(result.err, "configs/does_not_exist.toml")) << result.err;
}

TEST(FurrowCli, UnknownPluginIsALoadErrorThatListsWhereItLooked) {
  const ProcessResult result = run_furrow(
      {"check", "configs/ekf_pure_pursuit.toml", "--set", "estimator.type=\"nmhe_typo\""});
  EXPECT_EQ(result.exit_code, 4) << result.err;
  EXPECT_TRUE(contains(result.err, "estimator.type")) << result.err;
  EXPECT_TRUE(contains(result.err, "\"nmhe_typo\" not found")) << result.err;
  EXPECT_TRUE(contains(result.err, "libfurrow_nmhe_typo.so")) << result.err;
  EXPECT_TRUE(contains(result.err, FURROW_PLUGIN_DIR)) << result.err;
}

TEST(FurrowCli, PluginOfTheWrongKindForItsSlotIsALoadError) {
  const ProcessResult result =
      run_furrow({"check", "configs/ekf_pure_pursuit.toml", "--set", "controller.type=\"ekf\""});
  EXPECT_EQ(result.exit_code, 4) << result.err;
  EXPECT_TRUE(contains(result.err, "controller.type")) << result.err;
  EXPECT_TRUE(contains(result.err, "estimator")) << result.err;
}

TEST(FurrowCli, PluginsListsTheBuiltInPluginsWithKindVersionAndPath) {
  const ProcessResult result = run_furrow({"plugins"});
  EXPECT_EQ(result.exit_code, 0) << result.err;
  for (const char* part :
       {"ekf", "estimator", "sim", "hardware", "pure_pursuit", "controller", "libfurrow_ekf.so"}) {
    EXPECT_TRUE(contains(result.out, part)) << part << "\n" << result.out;
  }
  EXPECT_TRUE(contains(result.out, FURROW_PLUGIN_DIR)) << result.out;
}

TEST(FurrowCli, PluginsListsALibraryItCannotLoadWithWhy) {
  const std::string directory = temporary_directory("plugins-not-loadable");
  const std::string broken = directory + "/libfurrow_broken.so";
  const ProcessResult clean = run_furrow({"plugins", "--path", directory});
  EXPECT_EQ(clean.exit_code, 0) << clean.err;
  // An empty directory adds nothing to list (negative control).
  EXPECT_FALSE(contains(clean.out, "not loadable")) << clean.out;

  std::ofstream(broken) << "not a shared library\n";
  const ProcessResult result = run_furrow({"plugins", "--path", directory});
  EXPECT_EQ(result.exit_code, 0) << result.err;
  EXPECT_TRUE(
      contains(result.out, "\nnot loadable:\n  " + broken + ": cannot open plugin library: "))
      << result.out;
  EXPECT_TRUE(contains(result.out, " [open_failed]\n")) << result.out;
  // The loadable plugins are still listed.
  EXPECT_TRUE(contains(result.out, "libfurrow_ekf.so")) << result.out;
}

TEST(FurrowCli, ALibraryPathInTypeIsRelativeToTheConfigFileNotTheWorkingDirectory) {
  const std::filesystem::path directory = temporary_directory("relative-type");
  std::filesystem::create_directories(directory / "lib");
  std::filesystem::copy_file(std::string(FURROW_PLUGIN_DIR) + "/libfurrow_ekf.so",
                             directory / "lib/libfurrow_ekf.so",
                             std::filesystem::copy_options::overwrite_existing);
  const std::filesystem::path config = directory / "config.toml";
  std::ofstream(config) << "scenario = \"" << FURROW_SOURCE_DIR
                        << "/configs/ekf_pure_pursuit.toml\"\n[estimator]\ntype = "
                           "\"lib/libfurrow_ekf.so\"\n";
  // furrow runs from the source directory, where lib/libfurrow_ekf.so does not exist.
  const ProcessResult result = run_furrow({"check", config.string()});
  EXPECT_EQ(result.exit_code, 0) << result.err;

  // The same value given with --set is relative to the working directory (negative control).
  const ProcessResult from_cwd =
      run_furrow({"check", config.string(), "--set", "estimator.type=\"lib/libfurrow_ekf.so\""});
  EXPECT_EQ(from_cwd.exit_code, 4) << from_cwd.err;
  EXPECT_TRUE(contains(from_cwd.err, "plugin library " + std::string(FURROW_SOURCE_DIR) +
                                         "/lib/libfurrow_ekf.so not found"))
      << from_cwd.err;
}

TEST(FurrowCli, DescribeDocumentsEachParameterWithTypeDefaultRangeAndUnit) {
  const ProcessResult result = run_furrow({"describe", "sim"});
  EXPECT_EQ(result.exit_code, 0) << result.err;
  EXPECT_TRUE(contains(result.out, "sim ")) << result.out;
  EXPECT_TRUE(contains(result.out, "(hardware)")) << result.out;
  EXPECT_TRUE(contains(result.out, "default: ")) << result.out;
  EXPECT_TRUE(contains(result.out, "range: ")) << result.out;
}

TEST(FurrowCli, DescribePrintsIntegerRangesAsIntegersAndRealRangesAsReals) {
  const ProcessResult result = run_furrow({"describe", "nmpc"});
  EXPECT_EQ(result.exit_code, 0) << result.err;
  EXPECT_TRUE(
      contains(result.out, "  intervals  (integer)\n      default: 15    range: [1, 200]\n"))
      << result.out;
  EXPECT_TRUE(
      contains(result.out, "  horizon_s  (real, s)\n      default: 3.0    range: [0.01, 60.0]"))
      << result.out;
  EXPECT_FALSE(contains(result.out, "range: [1.0, 200.0]")) << result.out;
}

TEST(FurrowCli, SetOfATableExtendsTheConfigsTable) {
  // The scenario's seed 7 and mode stay; only period_s changes.
  const std::string out = temporary_directory("set-table-merge") + "/run";
  const ProcessResult result =
      run_furrow({"run", "configs/ekf_pure_pursuit.toml", "--set",
                  "run={period_s=0.1, duration_s=0.5}", "--quiet", "--out", out});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const std::string config = read_file(out + "/config.toml");
  EXPECT_TRUE(
      contains(config, "[run]\nperiod_s = 0.1\nmode = \"fast\"\nseed = 7\nduration_s = 0.5\n"))
      << config;
}

TEST(FurrowCli, CheckOfAFifoIsRefusedInsteadOfWaitingForAWriter) {
  const std::string fifo = temporary_directory("check-fifo") + "/config.toml";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const ProcessResult result = run_furrow({"check", fifo});
  EXPECT_EQ(result.exit_code, 3);
  EXPECT_EQ(result.err, fifo +
                            ": cannot open config file (not a regular file: a FIFO, socket or "
                            "device)\n" +
                            fifo + ": 1 error\n");
}

TEST(FurrowCli, DescribeOfAnUnknownPluginIsALoadError) {
  const ProcessResult result = run_furrow({"describe", "no_such_plugin"});
  EXPECT_EQ(result.exit_code, 4);
  EXPECT_TRUE(contains(result.err, "\"no_such_plugin\" not found")) << result.err;
}

TEST(FurrowCli, BenchPrintsTableOneForThePluginsOfTheGivenConfigs) {
  const ProcessResult result =
      run_furrow({"bench", "configs/ekf_pure_pursuit.toml", "--set", "run.duration_s=4"});
  EXPECT_EQ(result.exit_code, 0) << result.err;
  for (const char* part : {"Preparation step", "Feedback step", "Overall", "ekf", "pure_pursuit",
                           "measured in configs/ekf_pure_pursuit.toml"}) {
    EXPECT_TRUE(contains(result.out, part)) << part << "\n" << result.out;
  }
}

}  // namespace
}  // namespace furrow::testing
