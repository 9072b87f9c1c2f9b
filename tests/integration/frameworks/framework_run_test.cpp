// `furrow run configs/nmhe_nmpc.toml`, `ekf_nmpc.toml`, `ekf_lmpc.toml` and `nmhe_lmpc.toml`: each
// framework completes the paper's wet figure-8 on the simulated vehicle (seed 7), stays on track,
// never needs the fallback, keeps every command within the actuator bounds; the NMHE's learnt
// traction makes the NMPC track better than with the EKF, NMHE + NMPC tracks better than
// EKF + ISL-LMPC on the curves (the paper's findings), the LMPC's wheel-heading trailer steering
// beats the paper's inverse, and an LMPC with nothing but its type tracks the default scenario.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "process.hpp"

namespace furrow::testing {
namespace {

struct FrameworkRun {
  ProcessResult result;
  std::string directory;
  std::string summary;
};

/// Each (config, override) runs once per test process, whichever test asks first.
const FrameworkRun& run_of(const std::string& config, const std::string& override_setting = "",
                           const std::string& second_setting = "") {
  static std::map<std::string, FrameworkRun> runs;
  const std::string key = config + " " + override_setting + " " + second_setting;
  auto found = runs.find(key);
  if (found != runs.end()) return found->second;
  FrameworkRun run;
  run.directory = temporary_directory(config + (override_setting.empty() ? "" : "_set") +
                                      (second_setting.empty() ? "" : "_set2") + "_run");
  std::vector<std::string> arguments = {"run", "configs/" + config + ".toml", "--out",
                                        run.directory};
  if (!override_setting.empty()) {
    arguments.push_back("--set");
    arguments.push_back(override_setting);
  }
  if (!second_setting.empty()) {
    arguments.push_back("--set");
    arguments.push_back(second_setting);
  }
  run.result = run_furrow(arguments);
  if (run.result.exit_code == 0) run.summary = read_file(run.directory + "/summary.json");
  return runs.emplace(key, std::move(run)).first->second;
}

struct Tracking {
  double tractor_straight, tractor_curve, tractor_max, trailer_straight, trailer_curve;
  double tractor_mean, trailer_mean;
};

Tracking tracking_of(const FrameworkRun& run) {
  const std::string& s = run.summary;
  return {json_number(s, {"tracking", "tractor", "straight_mean_m"}),
          json_number(s, {"tracking", "tractor", "curve_mean_m"}),
          json_number(s, {"tracking", "tractor", "max_m"}),
          json_number(s, {"tracking", "trailer", "straight_mean_m"}),
          json_number(s, {"tracking", "trailer", "curve_mean_m"}),
          json_number(s, {"tracking", "tractor", "mean_m"}),
          json_number(s, {"tracking", "trailer", "mean_m"})};
}

class Framework : public ::testing::TestWithParam<std::string> {};

TEST_P(Framework, CompletesWithoutControllerFailuresOrFallbacks) {
  const FrameworkRun& run = run_of(GetParam());
  ASSERT_EQ(run.result.exit_code, 0) << run.result.err;
  EXPECT_EQ(json_number(run.summary, {"controller_failures"}), 0.0);
  EXPECT_EQ(json_number(run.summary, {"fallbacks"}), 0.0);
}

TEST_P(Framework, EveryCommandIsFiniteAndWithinTheActuatorBounds) {
  const FrameworkRun& run = run_of(GetParam());
  ASSERT_EQ(run.result.exit_code, 0) << run.result.err;
  std::stringstream log(read_file(run.directory + "/log.csv"));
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

INSTANTIATE_TEST_SUITE_P(OnTheWetFigureEight, Framework,
                         ::testing::Values(std::string("nmhe_nmpc"), std::string("ekf_nmpc"),
                                           std::string("ekf_lmpc"), std::string("nmhe_lmpc")));

/// Upper bounds on a run's mean errors, m (straight / curve, tractor and trailer) and on the
/// tractor's largest error.
struct TrackingBounds {
  double tractor_straight, tractor_curve, tractor_max, trailer_straight, trailer_curve;
};

/// Runs `config`, prints its tracking as `label` and holds it within `bounds`.
void expect_tracking_within(const std::string& config, const char* label,
                            const TrackingBounds& bounds) {
  const FrameworkRun& run = run_of(config);
  ASSERT_EQ(run.result.exit_code, 0) << run.result.err;
  const Tracking t = tracking_of(run);
  std::printf("%s: tractor %.3f / %.3f (max %.3f), trailer %.3f / %.3f m\n", label,
              t.tractor_straight, t.tractor_curve, t.tractor_max, t.trailer_straight,
              t.trailer_curve);
  EXPECT_LT(t.tractor_straight, bounds.tractor_straight);
  EXPECT_LT(t.tractor_curve, bounds.tractor_curve);
  EXPECT_LT(t.tractor_max, bounds.tractor_max);
  EXPECT_LT(t.trailer_straight, bounds.trailer_straight);
  EXPECT_LT(t.trailer_curve, bounds.trailer_curve);
}

TEST(EkfNmpcRun, TracksTheCurvesBetterThanThePapersFieldFigure) {
  // The paper's NMHE + NMPC on the field: tractor 33.09 cm on curves. Measured here (seeds 7,
  // 3, 11): tractor 22.4 / 22.6 / 21.7 cm straight, 11.2 / 11.2 / 11.1 cm on curves; trailer
  // 21.8 / 21.8 / 21.1 and 8.2 / 8.4 / 8.4 cm. The straight mean holds the standing start (the
  // reference leaves at 1 m/s while the vehicle accelerates with tau = 2.05 s: the 1.93 to
  // 1.94 m maximum). The curves were 24-25 cm with the EKF's traction fixed at 1 against the wet
  // patches' kappa = 0.7 (the comparison test below); the curve bounds guard the estimated one.
  expect_tracking_within("ekf_nmpc", "EKF + NMPC",
                         {.tractor_straight = 0.30,
                          .tractor_curve = 0.15,
                          .tractor_max = 2.3,
                          .trailer_straight = 0.30,
                          .trailer_curve = 0.12});
}

TEST(EkfNmpcRun, ATightQpTimeBudgetStillTracksAsWithoutOne) {
  // qp.max_time_us = 60 is less than a cold start's 9-12 interior-point iterations. The QP stops
  // at the first usable iterate past the budget, so no tick fails; the run used to end in a
  // safe stop after 10 failed ticks (150 us) or drift 21 m off the track (60 us). Measured:
  // tractor 22.2 / 11.3 cm, as without the budget.
  const FrameworkRun& run = run_of("ekf_nmpc", "controller.qp.max_time_us=60");
  ASSERT_EQ(run.result.exit_code, 0) << run.result.err;
  const Tracking t = tracking_of(run);
  const Tracking unbudgeted = tracking_of(run_of("ekf_nmpc"));
  std::printf("EKF + NMPC, qp.max_time_us = 60: tractor %.3f / %.3f m (without: %.3f / %.3f)\n",
              t.tractor_straight, t.tractor_curve, unbudgeted.tractor_straight,
              unbudgeted.tractor_curve);
  EXPECT_LT(t.tractor_straight, unbudgeted.tractor_straight + 0.01);
  EXPECT_LT(t.tractor_curve, unbudgeted.tractor_curve + 0.01);
  EXPECT_EQ(json_number(run.summary, {"controller_failures"}), 0.0);
}

/// Tracking after t = 20 s (summary.json's after_start), m.
struct SettledTracking {
  double tractor_straight, tractor_curve, trailer_straight, trailer_curve, max, steering_share;
};

SettledTracking settled_tracking_of(const FrameworkRun& run) {
  const std::string& s = run.summary;
  const auto after = [&](const char* body, const char* key) {
    return json_number(s, {"tracking", "after_start", body, key});
  };
  return {after("tractor", "straight_mean_m"),
          after("tractor", "curve_mean_m"),
          after("trailer", "straight_mean_m"),
          after("trailer", "curve_mean_m"),
          std::max(after("tractor", "max_m"), after("trailer", "max_m")),
          json_number(s, {"steering_at_bound", "after_start", "tractor_share"})};
}

TEST(NmpcDefaults, ANmpcWithNoKeyButItsTypeTracksTheDefaultScenario) {
  // [controller] type = "nmpc" and nothing else, with the NMHE on the wet figure-8 (seed 7).
  // Measured after t = 20 s: tractor 9.1 / 6.9 cm, trailer 8.5 / 5.6 cm (straight / curve), at
  // most 0.38 m, the tractor steering at its stop on 0.2 % of the ticks (seeds 3 and 11: 9.4 /
  // 8.5 and 8.3 / 8.2 cm). Until the defaults carried the hydrostat's R per full stroke and the
  // actuators' rate limits this run was 2.5 m off.
  const std::string directory = temporary_directory("nmpc_defaults");
  const std::string config = directory + "/nmpc_defaults.toml";
  {
    std::ofstream file(config);
    file << "scenario = \"" << FURROW_SOURCE_DIR
         << "/configs/scenarios/figure8_wet.toml\"\n[estimator]\ntype = \"nmhe\"\n"
         << "[controller]\ntype = \"nmpc\"\n";
  }
  FrameworkRun run;
  run.result = run_furrow({"run", config, "--out", directory + "/run"});
  ASSERT_EQ(run.result.exit_code, 0) << run.result.err;
  run.summary = read_file(directory + "/run/summary.json");
  const SettledTracking t = settled_tracking_of(run);
  EXPECT_LT(t.tractor_straight, 0.12);
  EXPECT_LT(t.tractor_curve, 0.12);
  EXPECT_LT(t.trailer_straight, 0.12);
  EXPECT_LT(t.trailer_curve, 0.12);
  EXPECT_LT(t.max, 0.6);
  EXPECT_LT(t.steering_share, 0.05);
  // Negative control: the old default R = 7 per %^2 on the hydrostat (measured 8 to 12 m off).
  FrameworkRun stiff;
  stiff.result = run_furrow({"run", config, "--out", directory + "/stiff", "--set",
                             "controller.weights.input_rate=[7.0, 7.0, 7.0]"});
  ASSERT_EQ(stiff.result.exit_code, 0) << stiff.result.err;
  stiff.summary = read_file(directory + "/stiff/summary.json");
  EXPECT_GT(settled_tracking_of(stiff).tractor_straight, 1.0);
}

TEST(EkfLmpcRun, StaysOnTheTrackWithinThePapersErrorRange) {
  // The paper's ISL-LMPC on the real vehicle: tractor 19 / 37 cm, trailer 15 / 33 cm (straight /
  // curve). Measured here (seed 7, whole run): tractor 21.8 / 14.7 cm, trailer 21.8 / 15.7 cm,
  // max 1.93 m (the standing start). Bounds: measured plus ~25 %; a controller that loses the
  // track is metres off.
  expect_tracking_within("ekf_lmpc", "EKF + LMPC",
                         {.tractor_straight = 0.28,
                          .tractor_curve = 0.21,
                          .tractor_max = 2.3,
                          .trailer_straight = 0.28,
                          .trailer_curve = 0.22});
}

TEST(NmheLmpcRun, StaysOnTheTrackWithTheLearntTractionAndDampedTractorInputRates) {
  // Measured (seed 7, whole run): tractor 20.7 / 9.5 cm, trailer 20.7 / 7.8 cm, max 1.93 m (the
  // standing start), with the config's learnt traction, no drift observer and R = diag(3, 3,
  // 0.01, 0.01). Below the paper's ISL-LMPC field figures on curves (tractor 37, trailer 33 cm).
  expect_tracking_within("nmhe_lmpc", "NMHE + LMPC",
                         {.tractor_straight = 0.28,
                          .tractor_curve = 0.14,
                          .tractor_max = 2.3,
                          .trailer_straight = 0.28,
                          .trailer_curve = 0.12});
}

/// Mean tractor and trailer errors after t = 20 s (the standing start), straight and curve.
struct AfterStart {
  double tractor_straight = 0, tractor_curve = 0, trailer_straight = 0, trailer_curve = 0;
};

AfterStart after_start_means(const std::string& directory) {
  std::stringstream log(read_file(directory + "/log.csv"));
  std::string line;
  std::getline(log, line);
  std::vector<std::string> header;
  std::stringstream names(line);
  for (std::string cell; std::getline(names, cell, ',');) header.push_back(cell);
  const auto column = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  const std::size_t t = column("t"), segment = column("segment"), tractor = column("err_tractor_m"),
                    trailer = column("err_trailer_m");
  double sums[4] = {0, 0, 0, 0};
  int counts[2] = {0, 0};
  while (std::getline(log, line)) {
    std::vector<std::string> cells;
    std::stringstream stream(line);
    for (std::string cell; std::getline(stream, cell, ',');) cells.push_back(cell);
    if (cells.size() <= std::max({t, segment, tractor, trailer}) || std::stod(cells[t]) < 20.0)
      continue;
    const int curve = cells[segment] == "curve" ? 1 : 0;
    sums[curve] += std::stod(cells[tractor]);
    sums[2 + curve] += std::stod(cells[trailer]);
    ++counts[curve];
  }
  EXPECT_GT(counts[0], 0);
  EXPECT_GT(counts[1], 0);
  return {sums[0] / counts[0], sums[1] / counts[1], sums[2] / counts[0], sums[3] / counts[1]};
}

TEST(LmpcDefaults, ALmpcWithNoKeyButItsTypeTracksTheDefaultScenario) {
  // `type = "lmpc"` alone (its defaults are the simulated vehicle's actuators) behind the EKF on
  // the paper's wet figure-8. Measured after the start (seed 7): tractor 9.0 / 14.7 cm, trailer
  // 9.0 / 15.7 cm; the envelope asks for 20 cm.
  const std::string directory = temporary_directory("lmpc_defaults");
  const std::string config = directory + "/lmpc_defaults.toml";
  std::ofstream(config) << "scenario = \"" << FURROW_SOURCE_DIR
                        << "/configs/scenarios/figure8_wet.toml\"\n[estimator]\ntype = "
                           "\"ekf\"\n[controller]\ntype = \"lmpc\"\n";
  const ProcessResult result = run_furrow({"run", config, "--out", directory + "/run"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  // Negative control: the same controller predicting with actuators that follow their commands
  // at once (no lag states) weaves: measured 24.1 cm on the straights (42.2 with the EKF's
  // traction fixed at 1), against 9.0 cm with the lag states.
  const ProcessResult lag_free =
      run_furrow({"run", config, "--out", directory + "/lag_free", "--set",
                  "controller.actuators.tractor_steering.time_constant_s=0.0", "--set",
                  "controller.actuators.trailer_steering.time_constant_s=0.0", "--set",
                  "controller.actuators.hydrostat.time_constant_s=0.0"});
  ASSERT_EQ(lag_free.exit_code, 0) << lag_free.err;
  const AfterStart m = after_start_means(directory + "/run");
  EXPECT_GT(after_start_means(directory + "/lag_free").tractor_straight, 2.0 * m.tractor_straight);
  std::printf("lmpc defaults after the start: tractor %.3f / %.3f, trailer %.3f / %.3f m\n",
              m.tractor_straight, m.tractor_curve, m.trailer_straight, m.trailer_curve);
  EXPECT_LT(m.tractor_straight, 0.20);
  EXPECT_LT(m.tractor_curve, 0.20);
  EXPECT_LT(m.trailer_straight, 0.20);
  EXPECT_LT(m.trailer_curve, 0.20);
}

TEST(FrameworkComparison, WheelHeadingTrailerSteeringHalvesTheTrailerErrorOfThePapersInverse) {
  const FrameworkRun& heading = run_of("ekf_lmpc");
  const FrameworkRun& paper = run_of("ekf_lmpc", "controller.trailer_steering=\"yaw_rate\"");
  ASSERT_EQ(heading.result.exit_code, 0) << heading.result.err;
  ASSERT_EQ(paper.result.exit_code, 0) << paper.result.err;
  const Tracking h = tracking_of(heading), p = tracking_of(paper);
  std::printf("EKF + LMPC, paper's trailer inverse: tractor %.3f / %.3f, trailer %.3f / %.3f m\n",
              p.tractor_straight, p.tractor_curve, p.trailer_straight, p.trailer_curve);
  // The paper's inverse sets eta delta^i + beta from the wanted yaw rate with beta measured; on
  // a towed trailer beta follows -eta delta^i and the steering runs to its stop (675 of 907
  // ticks at 25 deg). Measured trailer 55.3 / 59.3 cm against 27.2 / 18.3 cm; the tractors
  // agree within 1 cm.
  EXPECT_LT(2.0 * h.trailer_straight, p.trailer_straight);
  EXPECT_LT(2.0 * h.trailer_curve, p.trailer_curve);
  EXPECT_LT(h.tractor_curve, p.tractor_curve + 0.02);
}

/// EKF + NMPC with the paper's EKF: traction fixed at 1, its yaw process noise as tuned for it.
const FrameworkRun& papers_ekf_nmpc_run() {
  return run_of("ekf_nmpc", "estimator.traction=\"fixed\"",
                "estimator.noise.process_yaw_rad_per_sqrt_s=0.1");
}

TEST(FrameworkComparison, NmheLearntTractionMakesTheNmpcTrackBetterThanThePapersEkf) {
  const FrameworkRun& nmhe = run_of("nmhe_nmpc");
  const FrameworkRun& ekf = papers_ekf_nmpc_run();
  ASSERT_EQ(nmhe.result.exit_code, 0) << nmhe.result.err;
  ASSERT_EQ(ekf.result.exit_code, 0) << ekf.result.err;
  const Tracking n = tracking_of(nmhe), e = tracking_of(ekf);
  std::printf("NMHE + NMPC: tractor %.3f / %.3f (mean %.3f), trailer %.3f / %.3f (mean %.3f) m\n",
              n.tractor_straight, n.tractor_curve, n.tractor_mean, n.trailer_straight,
              n.trailer_curve, n.trailer_mean);
  // Same scenario (wet patches: mu 0.8, kappa and eta 0.7), seed and controller; only the
  // estimator differs. Measured (seeds 7, 3, 11): tractor mean 14.6 / 14.7 / 14.6 cm against the
  // paper's EKF's 24.5 / 24.8 / 24.3 cm; on curves 9.7 / 9.9 / 9.9 against 24.4 / 25.2 / 24.2 cm.
  // On the wet patches the full-traction model leaves 0.15 m of error that the NMHE's mu, kappa,
  // eta remove. Margins: 15 % on the whole run, 30 % on the curves, both sides of the hitch.
  EXPECT_LT(n.tractor_mean, 0.85 * e.tractor_mean);
  EXPECT_LT(n.trailer_mean, 0.85 * e.trailer_mean);
  EXPECT_LT(n.tractor_curve, 0.7 * e.tractor_curve);
  EXPECT_LT(n.trailer_curve, 0.7 * e.trailer_curve);
  EXPECT_LT(n.tractor_curve, 0.3309);  // The paper's field figure for NMHE + NMPC.
}

TEST(FrameworkComparison, TheEkfsEstimatedTractionHalvesItsCurveErrorAndTheNmheStaysAhead) {
  const FrameworkRun& nmhe = run_of("nmhe_nmpc");
  const FrameworkRun& estimated = run_of("ekf_nmpc");
  const FrameworkRun& fixed = papers_ekf_nmpc_run();
  ASSERT_EQ(nmhe.result.exit_code, 0) << nmhe.result.err;
  ASSERT_EQ(estimated.result.exit_code, 0) << estimated.result.err;
  ASSERT_EQ(fixed.result.exit_code, 0) << fixed.result.err;
  const Tracking n = tracking_of(nmhe), e = tracking_of(estimated), f = tracking_of(fixed);
  // Measured (seeds 7, 3, 11), tractor on curves: the EKF with its traction states 11.2 / 11.2 /
  // 11.1 cm, the paper's EKF 24.4 / 25.2 / 24.2 cm, the NMHE 9.7 / 9.9 / 9.9 cm; whole-run means
  // 16.1 / 16.2 / 15.8 against the NMHE's 14.6 / 14.7 / 14.6 cm. The fixed traction is the
  // negative control.
  EXPECT_LT(e.tractor_curve, 0.6 * f.tractor_curve);
  EXPECT_LT(e.trailer_curve, 0.6 * f.trailer_curve);
  EXPECT_LT(n.tractor_curve, e.tractor_curve);
  EXPECT_LT(n.trailer_curve, e.trailer_curve);
  EXPECT_LT(n.tractor_mean, e.tractor_mean);
  EXPECT_LT(n.trailer_mean, e.trailer_mean);
}

/// The paper's Sec. IV controller: an ISL-LMPC whose transforms assume full traction. (With the
/// paper's EKF as well, which learns no traction, the curves are 0.7 m off: too weak a yardstick.)
const FrameworkRun& papers_ekf_lmpc_run() {
  return run_of("ekf_lmpc", "controller.use_traction_estimates=false");
}

TEST(FrameworkComparison, NmheNmpcTracksBetterThanThePapersEkfIslLmpc) {
  const FrameworkRun& nmhe_nmpc = run_of("nmhe_nmpc");
  const FrameworkRun& ekf_lmpc = papers_ekf_lmpc_run();
  ASSERT_EQ(nmhe_nmpc.result.exit_code, 0) << nmhe_nmpc.result.err;
  ASSERT_EQ(ekf_lmpc.result.exit_code, 0) << ekf_lmpc.result.err;
  const Tracking n = tracking_of(nmhe_nmpc), l = tracking_of(ekf_lmpc);
  std::printf("EKF + the paper's ISL-LMPC: tractor %.3f / %.3f m, trailer %.3f / %.3f m\n",
              l.tractor_straight, l.tractor_curve, l.trailer_straight, l.trailer_curve);
  // The paper's finding (Sec. V) on the curves, both bodies. Measured: tractor 9.7 against
  // 14.7 cm, trailer 7.4 against 15.7 cm.
  EXPECT_LT(n.tractor_curve, 0.7 * l.tractor_curve);
  EXPECT_LT(n.trailer_curve, 0.7 * l.trailer_curve);
}

TEST(FrameworkComparison, TheLearntTractionCutsTheIslLmpcsCurveError) {
  const FrameworkRun& learnt = run_of("ekf_lmpc");
  const FrameworkRun& paper = papers_ekf_lmpc_run();
  ASSERT_EQ(learnt.result.exit_code, 0) << learnt.result.err;
  ASSERT_EQ(paper.result.exit_code, 0) << paper.result.err;
  const Tracking e = tracking_of(learnt), p = tracking_of(paper);
  std::printf("EKF (learnt traction) + ISL-LMPC: tractor %.3f / %.3f m, trailer %.3f / %.3f m\n",
              e.tractor_straight, e.tractor_curve, e.trailer_straight, e.trailer_curve);
  // The shipped ekf_lmpc inverts its transforms with the EKF's mu, kappa, eta; the paper's
  // version (the negative control) with 1, which the wet patches' kappa 0.7 make understeer.
  // Measured: tractor 10.1 against 14.7 cm, trailer 8.8 against 15.7 cm.
  EXPECT_LT(e.tractor_curve, 0.8 * p.tractor_curve);
  EXPECT_LT(e.trailer_curve, 0.7 * p.trailer_curve);
}

}  // namespace
}  // namespace furrow::testing
