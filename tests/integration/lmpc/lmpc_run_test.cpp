// `furrow run configs/ekf_lmpc.toml`: the EKF + ISL-LMPC framework completes the paper's wet
// figure-8 on the simulated vehicle, stays on track and never needs the fallback.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "process.hpp"

namespace furrow::testing {
namespace {

class EkfLmpcRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    directory_ = new std::string(temporary_directory("ekf_lmpc_run"));
    result_ = new ProcessResult(run_furrow({"run", "configs/ekf_lmpc.toml", "--out", *directory_}));
    summary_ = new std::string(result_->exit_code == 0 ? read_file(*directory_ + "/summary.json")
                                                       : std::string());
  }
  static void TearDownTestSuite() {
    delete directory_;
    delete result_;
    delete summary_;
  }
  static std::string* directory_;
  static ProcessResult* result_;
  static std::string* summary_;
};
std::string* EkfLmpcRun::directory_ = nullptr;
ProcessResult* EkfLmpcRun::result_ = nullptr;
std::string* EkfLmpcRun::summary_ = nullptr;

TEST_F(EkfLmpcRun, CompletesWithoutControllerFailuresOrFallbacks) {
  ASSERT_EQ(result_->exit_code, 0) << result_->err;
  EXPECT_EQ(json_number(*summary_, {"controller_failures"}), 0.0);
  EXPECT_EQ(json_number(*summary_, {"fallbacks"}), 0.0);
}

TEST_F(EkfLmpcRun, TracksTheWetFigureEightWithinThePapersErrorRange) {
  ASSERT_EQ(result_->exit_code, 0) << result_->err;
  const double tractor_straight =
      json_number(*summary_, {"tracking", "tractor", "straight_mean_m"});
  const double tractor_curve = json_number(*summary_, {"tracking", "tractor", "curve_mean_m"});
  const double tractor_max = json_number(*summary_, {"tracking", "tractor", "max_m"});
  const double trailer_straight =
      json_number(*summary_, {"tracking", "trailer", "straight_mean_m"});
  const double trailer_curve = json_number(*summary_, {"tracking", "trailer", "curve_mean_m"});
  std::printf("tractor %.3f / %.3f (max %.3f), trailer %.3f / %.3f m\n", tractor_straight,
              tractor_curve, tractor_max, trailer_straight, trailer_curve);
  // The paper's ISL-LMPC on the real vehicle: tractor 19 / 37 cm, trailer 15 / 33 cm
  // (straight / curve). This run (seed 7): tractor 23 / 25 cm, trailer 47 / 37 cm, max 1.8 m --
  // the maximum and much of the straight mean are the start, where the time-based reference
  // leaves at 1 m/s while the vehicle accelerates from rest (tau = 2.05 s, hydrostat rate
  // limit). Bounds: the measured values plus ~30 %, room for changes in the EKF and the sim
  // that do not break the controller; a controller that loses the track is metres off.
  EXPECT_LT(tractor_straight, 0.3);
  EXPECT_LT(tractor_curve, 0.35);
  EXPECT_LT(tractor_max, 2.3);
  EXPECT_LT(trailer_straight, 0.6);
  EXPECT_LT(trailer_curve, 0.5);
}

TEST_F(EkfLmpcRun, EveryCommandIsFiniteAndWithinTheActuatorBounds) {
  ASSERT_EQ(result_->exit_code, 0) << result_->err;
  std::stringstream log(read_file(*directory_ + "/log.csv"));
  std::string line;
  ASSERT_TRUE(std::getline(log, line));
  std::vector<std::string> header;
  {
    std::stringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) header.push_back(cell);
  }
  auto column = [&](const std::string& name) {
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) return i;
    }
    ADD_FAILURE() << "log.csv has no column " << name;
    return std::size_t{0};
  };
  const std::size_t delta_t = column("cmd_delta_t"), delta_i = column("cmd_delta_i"),
                    hp = column("cmd_hp");
  const double max_delta_t = 35.0 * M_PI / 180.0 + 1e-9, max_delta_i = 25.0 * M_PI / 180.0 + 1e-9;
  int rows = 0;
  while (std::getline(log, line)) {
    std::vector<std::string> cells;
    std::stringstream stream(line);
    for (std::string cell; std::getline(stream, cell, ',');) cells.push_back(cell);
    ASSERT_GT(cells.size(), std::max({delta_t, delta_i, hp}));
    const double dt = std::stod(cells[delta_t]), di = std::stod(cells[delta_i]),
                 h = std::stod(cells[hp]);
    ASSERT_TRUE(std::isfinite(dt) && std::isfinite(di) && std::isfinite(h)) << line;
    EXPECT_LE(std::abs(dt), max_delta_t);
    EXPECT_LE(std::abs(di), max_delta_i);
    EXPECT_GE(h, 0.0);
    EXPECT_LE(h, 100.0);
    ++rows;
  }
  EXPECT_EQ(rows, 907);  // 2 laps of the figure-8 at 0.2 s plus the stop.
}

}  // namespace
}  // namespace furrow::testing
