// The controller fallback chain end to end through `furrow run` and `furrow check`: the next
// controller computes a refused tick's command, switches are bumpless (the commanded steering
// never moves more than its rate limit x period across one) and logged with their reason in
// events.csv and counted in summary.json; the fallbacks are kept warm (fed and prepared on every
// tick, serial and in the parallel worker); the chain is validated like the primary.
// EKF on the default scenario, 20 s at 0.2 s (101 ticks); faults from tick 50 (10 s).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "fault_run_support.hpp"

namespace furrow::testing {
namespace {

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

/// A primary that steers `steering_rad` and throws on its feedback calls 50 .. 74, with
/// `fallback` (TOML lines) after it.
std::string failing_primary(const std::string& fallback, double steering_rad = 0.5) {
  return fault_config("ekf", "faulty_controller",
                      "steering_rad = " + std::to_string(steering_rad) +
                          "\nfault = \"throw\"\nstart_tick = 50\ntick_count = 25\n" + fallback);
}

const std::string kPurePursuitFallback = "[controller.fallback]\ntype = \"pure_pursuit\"\n";

/// The largest change of the commanded tractor steering from one tick to the next over the
/// ticks [first, last].
double largest_steering_step(const FaultRun& run, std::size_t first, std::size_t last) {
  const std::vector<double> steering = run.column("cmd_delta_t");
  double largest = 0.0;
  for (std::size_t k = first + 1; k <= last && k < steering.size(); ++k) {
    largest = std::max(largest, std::abs(steering[k] - steering[k - 1]));
  }
  return largest;
}

/// Rows of events.csv whose phase is `phase`, without their time.
std::vector<std::string> event_lines(const FaultRun& run, const std::string& phase) {
  std::vector<std::string> lines;
  std::ifstream events(run.output_directory + "/events.csv");
  for (std::string line; std::getline(events, line);) {
    const std::size_t first = line.find(',');
    if (first == std::string::npos) continue;
    const std::string rest = line.substr(first + 1);
    const std::size_t second = rest.find(',');
    if (rest.substr(second + 1, phase.size() + 1) == phase + ",") lines.push_back(rest);
  }
  return lines;
}

TEST(FallbackChainRun, TheFallbackDrivesExactlyThePrimarysFailedTicks) {
  const FaultRun run = run_fault_config("chain_switch", failing_primary(kPurePursuitFallback));
  ASSERT_EQ(run.process.exit_code, 0) << run.process.err;  // 25 of 101 ticks: within 0.25.
  ASSERT_EQ(run.rows.size(), 101u);
  EXPECT_EQ(unsafe_commands(run), std::vector<std::string>{});
  EXPECT_EQ(run.times_where("fallback"), tick_times(10.0, 15.0));
  const std::vector<double> source = run.column("cmd_source");
  EXPECT_EQ(std::count(source.begin(), source.end(), 1.0), 25);
  EXPECT_EQ(std::count(source.begin(), source.end(), -1.0), 0);
  EXPECT_GT(run.column("cmd_hp")[50], 10.0);  // Pure pursuit drives on; the hold would be 0.
  EXPECT_EQ(json_number(run.summary, {"controller_chain", "switches"}), 2.0);
  EXPECT_EQ(json_number(run.summary, {"controller_chain", "primary_ticks"}), 76.0);
  EXPECT_EQ(json_number(run.summary, {"controller_chain", "hold_ticks"}), 0.0);
  EXPECT_EQ(json_number(run.summary, {"fallbacks"}), 25.0);
  EXPECT_TRUE(contains(run.summary,
                       "{\"instance\": \"controller.fallback\", \"type\": "
                       "\"pure_pursuit\", \"ticks\": 25}"))
      << run.summary;
  EXPECT_EQ(event_lines(run, "switch"),
            (std::vector<std::string>{
                "controller,switch,degraded,\"to controller.fallback (pure_pursuit): controller "
                "(faulty_controller): feedback threw: injected exception in feedback call 50\"",
                "controller,switch,degraded,\"back to controller (faulty_controller)\""}));
}

TEST(FallbackChainRun, TheFallbacksDiagnosticsAreLoggedOnEveryTick) {
  const FaultRun run = run_fault_config("chain_diagnostics", failing_primary(kPurePursuitFallback));
  ASSERT_EQ(run.rows.size(), 101u) << run.process.err;
  // Pure pursuit's four diagnostics as fb1_ columns (link 1: controller.fallback), filled on
  // every tick since the fallback is fed every tick, not only on the 25 it drove.
  for (const char* name : {"fb1_cross_track_m", "fb1_trailer_cross_track_m",
                           "fb1_along_track_lag_m", "fb1_lookahead_m"}) {
    const std::vector<double> values = run.column(name);
    ASSERT_EQ(values.size(), 101u) << name;
    EXPECT_EQ(
        std::count_if(values.begin(), values.end(), [](double v) { return std::isfinite(v); }), 101)
        << name;
  }
  EXPECT_GT(run.column("fb1_lookahead_m")[60], 0.0);
  // Negative control: a run without a fallback has no fb1_ column.
  const FaultRun alone = run_fault_config("chain_diagnostics_alone", failing_primary(""));
  EXPECT_EQ(std::count_if(alone.header.begin(), alone.header.end(),
                          [](const std::string& column) { return column.rfind("fb1_", 0) == 0; }),
            0);
}

TEST(FallbackChainRun, BothSwitchesAreBumplessWithinTheSteeringRateLimit) {
  // Rate limit 0.5 rad/s x 0.2 s: 0.1 rad per tick. The primary holds 0.5 rad; pure pursuit,
  // fed the whole run, wants the opposite lock to get back on the path.
  const FaultRun run = run_fault_config("chain_bumpless", failing_primary(kPurePursuitFallback));
  ASSERT_EQ(run.rows.size(), 101u) << run.process.err;
  EXPECT_LE(largest_steering_step(run, 48, 85), 0.1 + 1e-9);
  EXPECT_NE(run.column("cmd_delta_t")[52], 0.5);  // The fallback did steer elsewhere.
}

TEST(FallbackChainRunNegativeControl, WithoutTheRampTheSwitchJumpsTheSteering) {
  const FaultRun run =
      run_fault_config("chain_bump", failing_primary(kPurePursuitFallback),
                       {"--set", "vehicle.tractor_steer_rate_limit_rad_per_s=100"});
  ASSERT_EQ(run.rows.size(), 101u) << run.process.err;
  EXPECT_GT(largest_steering_step(run, 48, 85), 0.3);
}

TEST(FallbackChainRun, AFailingFallbackPassesTheTickToTheNextAndTheHoldComesLast) {
  // The first fallback returns NaN on its calls 50 and 51; it is fed every tick, so these are
  // ticks 50 and 51. The second fails (a failed status) on tick 51 only.
  const FaultRun run = run_fault_config(
      "chain_three",
      failing_primary("[controller.fallback]\ntype = \"faulty_controller\"\nfault = \"nan\"\n"
                      "start_tick = 50\ntick_count = 2\n"
                      "[controller.fallback.fallback]\ntype = \"faulty_controller\"\n"
                      "fault = \"fail\"\nstart_tick = 51\n",
                      0.0),
      {"--set", "run.max_fallback_share=1"});
  ASSERT_EQ(run.process.exit_code, 0) << run.process.err;
  EXPECT_EQ(unsafe_commands(run), std::vector<std::string>{});
  const std::vector<double> source = run.column("cmd_source");
  EXPECT_EQ(source[49], 0.0);
  EXPECT_EQ(source[50], 2.0);
  EXPECT_EQ(source[51], -1.0);
  EXPECT_EQ(run.column("cmd_hp")[51], 0.0);
  EXPECT_EQ(source[52], 1.0);
  EXPECT_EQ(json_number(run.summary, {"controller_chain", "hold_ticks"}), 1.0);
  const std::vector<std::string> switches = event_lines(run, "switch");
  ASSERT_GE(switches.size(), 2u);
  // events.csv keeps the first 240 characters of a message.
  EXPECT_TRUE(switches[1].starts_with(
      "controller,switch,degraded,\"to the hold command: controller (faulty_controller): "
      "feedback threw: injected exception in feedback call 51; controller.fallback "
      "(faulty_controller): non-finite command; controller.fallback.fallback "
      "(faulty_controller): injected failure in"))
      << switches[1];
}

TEST(FallbackChainRun, FallbacksAreFedAndPreparedOnEveryTickSerialAndParallel) {
  // A healthy primary: the fallback's failures on its feedback call 30 and prepare call 40 can
  // only show when it runs on every tick, used or not.
  for (const char* parallel : {"false", "true"}) {
    SCOPED_TRACE(parallel);
    for (const auto& [hook, tick] : {std::pair{"feedback", 30}, std::pair{"prepare", 40}}) {
      const FaultRun run = run_fault_config(
          "chain_warm",
          fault_config("ekf", "pure_pursuit",
                       std::string("[controller.fallback]\ntype = \"faulty_controller\"\n") +
                           "fault = \"fail\"\nhook = \"" + hook +
                           "\"\nstart_tick = " + std::to_string(tick) + "\n"),
          {"--set", std::string("run.parallel_prepare=") + parallel});
      ASSERT_EQ(run.process.exit_code, 0) << run.process.err;
      EXPECT_EQ(run.times_where("fallback"), std::vector<double>{});
      EXPECT_EQ(event_lines(run, hook),
                std::vector<std::string>{std::string("controller.fallback,") + hook +
                                         ",failed,\"injected failure in " + hook + "\""});
      std::ifstream events(run.output_directory + "/events.csv");
      std::string header, first;
      std::getline(events, header);
      std::getline(events, first);
      EXPECT_EQ(first.substr(0, first.find(',')), tick == 30 ? "6" : "8");
    }
  }
}

TEST(FallbackChainRun, FurrowCheckValidatesTheWholeChainWithItsPlaces) {
  const std::string directory = temporary_directory("chain_check");
  const std::string config = directory + "/chain.toml";
  std::ofstream(config) << fault_config(
      "ekf", "pure_pursuit",
      "[controller.fallback]\ntype = \"lmpc\"\nhorizon_stepz = 3\n"
      "[controller.fallback.fallback]\nlookahead_min_m = 1.0\n");
  const ProcessResult result = run_furrow({"check", config});
  EXPECT_EQ(result.exit_code, 3) << result.err;
  EXPECT_TRUE(contains(result.err, config + ":12:1: controller.fallback.horizon_stepz: "))
      << result.err;
  EXPECT_TRUE(contains(result.err, config + ":13:")) << result.err;
  EXPECT_TRUE(contains(result.err,
                       "controller.fallback.fallback.type: missing "
                       "required key (string)"))
      << result.err;
  const ProcessResult run = run_furrow({"run", config, "--out", directory + "/out"});
  EXPECT_EQ(run.exit_code, 3) << run.err;
}

TEST(FallbackChainRun, AFallbackThatIsNotATableOrNotAControllerIsRefused) {
  const std::string directory = temporary_directory("chain_check_kinds");
  const std::string string_config = directory + "/string.toml";
  std::ofstream(string_config) << fault_config("ekf", "pure_pursuit", "fallback = \"lmpc\"\n");
  const ProcessResult as_string = run_furrow({"check", string_config});
  EXPECT_EQ(as_string.exit_code, 3) << as_string.err;
  EXPECT_TRUE(contains(as_string.err, string_config + ":10:1: controller.fallback: expected "
                                                      "table"))
      << as_string.err;
  const std::string estimator_config = directory + "/estimator.toml";
  std::ofstream(estimator_config) << fault_config("ekf", "pure_pursuit",
                                                  "[controller.fallback]\ntype = \"ekf\"\n");
  const ProcessResult wrong_kind = run_furrow({"check", estimator_config});
  EXPECT_EQ(wrong_kind.exit_code, 4) << wrong_kind.err;
  EXPECT_TRUE(contains(wrong_kind.err, estimator_config + ":11:")) << wrong_kind.err;
  EXPECT_TRUE(contains(wrong_kind.err, "controller.fallback.type: ")) << wrong_kind.err;
}

}  // namespace
}  // namespace furrow::testing
