// `furrow plot` and `furrow run --plot`: Fig. 4 as a non-empty PNG of 1500 x 900 px with six
// panels (the PNG's IHDR header, the script's plots.json and exit status); a missing column
// or a missing interpreter is a clear error with its exit code.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "results_test_support.hpp"

namespace furrow::testing {
namespace {

struct PngSize {
  std::uint32_t width = 0, height = 0;
};

/// Width and height from the IHDR chunk, which the PNG signature's 8 bytes and the chunk's
/// length and type (8 bytes) precede, big-endian.
PngSize png_size(const std::string& path) {
  const std::string bytes = read_file(path);
  EXPECT_GE(bytes.size(), 24u) << path;
  EXPECT_EQ(bytes.substr(1, 3), "PNG") << path;
  EXPECT_EQ(bytes.substr(12, 4), "IHDR") << path;
  if (bytes.size() < 24) return {};
  auto word = [&](std::size_t at) {
    std::uint32_t value = 0;
    for (std::size_t i = 0; i < 4; ++i)
      value = value << 8 | static_cast<unsigned char>(bytes[at + i]);
    return value;
  };
  return {word(16), word(20)};
}

void expect_fig4(const std::string& directory) {
  const std::string png = directory + "/fig4.png";
  ASSERT_TRUE(std::filesystem::exists(png)) << png;
  EXPECT_GT(std::filesystem::file_size(png), 20000u);
  const PngSize size = png_size(png);
  EXPECT_EQ(size.width, 1500u);
  EXPECT_EQ(size.height, 900u);
  const std::string manifest = read_file(directory + "/plots.json");
  EXPECT_EQ(json_number(manifest, {"fig4.png", "panels"}), 6.0) << manifest;
  EXPECT_EQ(json_number(manifest, {"fig4.png", "width_px"}), 1500.0) << manifest;
}

TEST(FurrowPlot, OneAndSeveralRunsGiveFig4WithSixPanelsAt1500By900) {
  const std::string root = temporary_directory("plot-runs");
  record_run("ekf_pure_pursuit", 20.0, root + "/a");
  record_run("ekf_pure_pursuit", 20.0, root + "/b", {"run.seed=3"});
  const ProcessResult one = run_furrow({"plot", root + "/a", "--out", root + "/one"});
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_TRUE(contains(one.out, "fig4.png (6 panels, 1500 x 900 px)")) << one.out;
  expect_fig4(root + "/one");
  const ProcessResult both =
      run_furrow({"plot", root + "/a", root + "/b", "--out", root + "/both", "--svg"});
  ASSERT_EQ(both.exit_code, 0) << both.err;
  expect_fig4(root + "/both");
  EXPECT_GT(std::filesystem::file_size(root + "/both/fig4.svg"), 20000u);
}

TEST(FurrowPlot, SweepDirectoryGivesTheEnvelopeMapAndBoxPlotsPerCell) {
  const std::string root = temporary_directory("plot-sweep");
  std::ofstream(root + "/tiny.toml")
      << "strategies = [\"" << FURROW_SOURCE_DIR << "/configs/ekf_pure_pursuit.toml\"]\n"
      << "seeds = [7, 3]\nset = [\"run.duration_s=24\"]\n[[scenarios]]\nname = \"wet\"\n"
      << "[vary]\n\"reference.speed_mps\" = [1.0, 1.2]\n";
  const ProcessResult sweep = run_furrow(
      {"sweep", root + "/tiny.toml", "--out", root + "/sweep", "--jobs", "1", "--no-progress"});
  ASSERT_EQ(sweep.exit_code, 0) << sweep.err;
  const ProcessResult result = run_furrow({"plot", root + "/sweep", "--out", root + "/plots"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const PngSize size = png_size(root + "/plots/sweep_boxplots.png");
  EXPECT_EQ(size.width, 1200u);
  EXPECT_EQ(size.height, 500u);
  EXPECT_EQ(json_number(read_file(root + "/plots/plots.json"), {"sweep_boxplots.png", "panels"}),
            2.0);
  // The envelope map: a row per scenario cell (2), a column per strategy (1), one panel.
  const PngSize map = png_size(root + "/plots/sweep_envelope.png");
  EXPECT_EQ(map.width, 700u);
  EXPECT_EQ(map.height, 244u);
  EXPECT_EQ(json_number(read_file(root + "/plots/plots.json"), {"sweep_envelope.png", "panels"}),
            1.0);
  // A summary.json without its cells is named, with exit code 11.
  std::ofstream(root + "/sweep/summary.json", std::ios::trunc) << "{\"runs\": 4}\n";
  const ProcessResult broken = run_furrow({"plot", root + "/sweep", "--out", root + "/plots2"});
  EXPECT_EQ(broken.exit_code, 11);
  EXPECT_TRUE(contains(broken.err, "furrow plot: " + root +
                                       "/sweep/summary.json: no 'cells' (needed for the envelope "
                                       "map)"))
      << broken.err;
}

TEST(FurrowPlot, RunWithPlotDrawsTheRunsFigures) {
  const std::string root = temporary_directory("plot-run-option");
  const ProcessResult result =
      run_furrow({"run", "configs/ekf_pure_pursuit.toml", "--set", "run.duration_s=10", "--out",
                  root, "--quiet", "--plot"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  expect_fig4(root + "/plots");
}

TEST(FurrowPlot, MissingColumnIsNamedWithTheFileAndExitCode11) {
  const std::string root = temporary_directory("plot-missing-column");
  record_run("ekf_pure_pursuit", 6.0, root + "/a");
  std::string text = read_file(root + "/a/log.csv");
  text.replace(text.find("err_tractor_m"), 13, "err_renamed_m");
  std::ofstream(root + "/a/log.csv", std::ios::trunc) << text;
  const ProcessResult result = run_furrow({"plot", root + "/a", "--out", root + "/plots"});
  EXPECT_EQ(result.exit_code, 11);
  EXPECT_TRUE(contains(result.err, "furrow plot: " + root +
                                       "/a/log.csv: missing column 'err_tractor_m' (needed for "
                                       "the error plot)"))
      << result.err;
  EXPECT_FALSE(std::filesystem::exists(root + "/plots/fig4.png"));
}

TEST(FurrowPlot, MissingInterpreterIsNamedWithExitCode10) {
  const std::string root = temporary_directory("plot-no-python");
  record_run("ekf_pure_pursuit", 2.0, root + "/a");
  ::setenv("FURROW_PYTHON", "/nonexistent/python3", 1);
  const ProcessResult result = run_furrow({"plot", root + "/a", "--out", root + "/plots"});
  ::unsetenv("FURROW_PYTHON");
  EXPECT_EQ(result.exit_code, 10);
  EXPECT_TRUE(contains(result.err, "furrow plot: cannot start /nonexistent/python3: "))
      << result.err;
}

}  // namespace
}  // namespace furrow::testing
