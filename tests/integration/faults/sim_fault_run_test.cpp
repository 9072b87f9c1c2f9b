// Every fault class the sim injects (docs/sim.md "Faults"), end to end through `furrow run`:
// the run completes or stops safely as configured, no non-finite or out-of-range command
// reaches the vehicle (by the log and by the vehicle's own record), the fallback or the safe
// stop comes within the stated number of ticks, and the log says why (hw_fault_*, *_result).
// EKF + pure pursuit on the default scenario, 20 s at 0.2 s (101 ticks); faults at 10 s.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "fault_run_support.hpp"

namespace furrow::testing {
namespace {

std::string with_faults(const std::string& faults) {
  return fault_config("ekf", "pure_pursuit", "[hardware.faults]\n" + faults + "\n");
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(SimFaultRun, TheSafetyCheckFindsANonFiniteOrOutOfRangeCommand) {
  // Negative control for unsafe_commands(): one bad cell of each kind is reported.
  FaultRun run;
  run.header = {"t",        "cmd_delta_t",    "cmd_delta_i",
                "cmd_hp",   "hw_rx_delta_t",  "hw_rx_delta_i",
                "hw_rx_hp", "hw_bad_commands"};
  run.rows = {{"0", "0.1", "0", "50", "0.1", "0", "50", "0"},
              {"0.2", "nan", "0", "50", "0.1", "0", "50", "0"},
              {"0.4", "0", "0.5", "50", "0", "0.5", "50", "0"},
              {"0.6", "0", "0", "50", "0", "0", "101", "2"}};
  const std::vector<std::string> problems = unsafe_commands(run);
  // 0.2 s: a NaN sent and a mismatch; 0.4 s: 0.5 rad beyond the trailer's 0.436 rad, sent
  // and received; 0.6 s: 101 % received and a mismatch; the sim's own count.
  ASSERT_EQ(problems.size(), 7u);
  EXPECT_EQ(problems[0], "t = 0.200000: delta_t cmd nan");
  EXPECT_EQ(problems[2], "t = 0.400000: delta_i cmd 0.500000");
  EXPECT_EQ(problems[5], "t = 0.600000: hp received 101.000000 but logged 50.000000");
  EXPECT_EQ(problems[6], "the sim counted 2.000000 bad commands");
}

TEST(SimFaultRun, AReadFailureShorterThanTheSensorTimeoutFallsBackOnEachFailedTick) {
  const FaultRun run = run_fault_config(
      "read_failure",
      with_faults("io_failures = [ { start_s = 10.0, duration_s = 1.0, call = \"read\" } ]"));
  ASSERT_EQ(run.process.exit_code, 0) << run.process.err;
  ASSERT_EQ(run.rows.size(), 101u);
  EXPECT_EQ(unsafe_commands(run), std::vector<std::string>{});
  const std::vector<double> window = tick_times(10.0, 11.0);  // 5 ticks, 10.0 .. 10.8 s.
  EXPECT_EQ(run.times_where("hw_fault_read"), window);
  // The fallback comes on the first failed tick (0 ticks late) and ends with the fault.
  EXPECT_EQ(run.times_where("fallback"), window);
  const std::vector<double> hw_result = run.column("hw_result");
  const std::vector<double> hp = run.column("cmd_hp");
  for (std::size_t k = 50; k < 55; ++k) {
    EXPECT_EQ(hw_result[k], 2.0) << k;
    EXPECT_EQ(hp[k], 0.0) << k;  // The fallback: hydrostat to 0, steering held.
  }
  EXPECT_EQ(json_number(run.summary, {"fallbacks"}), 5.0);
  EXPECT_EQ(json_number(run.summary, {"sensor", "stale_reads"}), 5.0);
}

TEST(SimFaultRun, AReadFailureLongerThanTheSensorTimeoutEndsInASafeStopAndExitCode8) {
  const FaultRun run = run_fault_config(
      "read_failure_timeout",
      with_faults("io_failures = [ { start_s = 10.0, duration_s = 5.0, call = \"read\" } ]"));
  ASSERT_EQ(run.process.exit_code, 8) << run.process.err;
  EXPECT_EQ(unsafe_commands(run), std::vector<std::string>{});
  // Last fresh read at 9.8 s; the data is 1.2 s old at 11.0 s, past the 1 s timeout: the
  // safe stop goes out on the 6th failed tick.
  ASSERT_EQ(run.rows.size(), 56u);
  EXPECT_EQ(run.column("t").back(), 55 * 0.2);
  EXPECT_EQ(run.column("cmd_mode").back(), 1.0);
  EXPECT_EQ(run.column("hw_rx_mode").back(), 1.0);  // The vehicle got the safe stop.
  EXPECT_EQ(run.column("hw_fault_read").back(), 1.0);
  const std::string message =
      "no sensor data for 1.2 s (hardware 'sim': sim fault: injected read failure): safe stop "
      "sent";
  EXPECT_TRUE(contains(run.process.err, message)) << run.process.err;
  EXPECT_TRUE(contains(run.summary, "\"outcome\": \"sensor_timeout\"")) << run.summary;
}

TEST(SimFaultRun, AWriteFailureWithinTheToleranceIsLoggedAndTheRunCompletes) {
  const FaultRun run = run_fault_config(
      "write_failure",
      with_faults("io_failures = [ { start_s = 10.0, duration_s = 0.6, call = \"write\" } ]"));
  ASSERT_EQ(run.process.exit_code, 0) << run.process.err;
  EXPECT_EQ(unsafe_commands(run), std::vector<std::string>{});
  const std::vector<double> window = tick_times(10.0, 10.6);
  EXPECT_EQ(run.times_where("hw_fault_write"), window);
  const std::vector<double> hw_result = run.column("hw_result");
  for (std::size_t k = 50; k < 53; ++k) EXPECT_EQ(hw_result[k], 2.0) << k;
  EXPECT_EQ(json_number(run.summary, {"faults"}), 3.0);
}

TEST(SimFaultRun, AWriteFailureBeyondTheToleranceEndsTheRunWithExitCode6) {
  const FaultRun run = run_fault_config(
      "write_failure_fault",
      with_faults("io_failures = [ { start_s = 10.0, duration_s = 5.0, call = \"write\" } ]"));
  ASSERT_EQ(run.process.exit_code, 6) << run.process.err;
  EXPECT_EQ(unsafe_commands(run), std::vector<std::string>{});
  // fault_tolerance_ticks = 5: the run stops on the 5th failed write, at 10.8 s. The write
  // path itself is down, so the safe stop cannot go through, and the message says so.
  EXPECT_EQ(run.rows.size(), 55u);
  EXPECT_EQ(run.column("t").back(), 54 * 0.2);
  EXPECT_TRUE(contains(run.process.err,
                       "hardware write failed on 5 consecutive ticks: sim fault: injected write "
                       "failure; safe stop failed: sim fault: injected write failure"))
      << run.process.err;
  EXPECT_TRUE(contains(run.summary, "\"outcome\": \"fault\"")) << run.summary;
}

TEST(SimFaultRun, NanInfAndFrozenChannelsNeverReachTheCommand) {
  for (const char* fault :
       {"{ start_s = 10.0, duration_s = 2.0, channel = \"all\", mode = \"nan\" }",
        "{ start_s = 10.0, duration_s = 2.0, channel = \"gnss\", mode = \"inf\" }",
        "{ start_s = 10.0, duration_s = 2.0, channel = \"all\", mode = \"frozen\" }"}) {
    SCOPED_TRACE(fault);
    const FaultRun run =
        run_fault_config("sensor_fault", with_faults(std::string("sensors = [ ") + fault + " ]"));
    ASSERT_EQ(run.process.exit_code, 0) << run.process.err;
    ASSERT_EQ(run.rows.size(), 101u);
    EXPECT_EQ(unsafe_commands(run), std::vector<std::string>{});
    EXPECT_EQ(run.times_where("hw_fault_sensor"), tick_times(10.0, 12.0));
  }
}

TEST(SimFaultRun, StuckAndSaturatedActuatorsLeaveEveryCommandInRange) {
  for (const char* fault : {"{ start_s = 10.0, duration_s = 5.0, actuator = \"tractor_steering\", "
                            "mode = \"saturated_max\" }",
                            "{ start_s = 10.0, duration_s = 5.0, actuator = \"hydrostat\", "
                            "mode = \"stuck\" }"}) {
    SCOPED_TRACE(fault);
    const FaultRun run = run_fault_config(
        "actuator_fault", with_faults(std::string("actuators = [ ") + fault + " ]"));
    ASSERT_EQ(run.process.exit_code, 0) << run.process.err;
    EXPECT_EQ(unsafe_commands(run), std::vector<std::string>{});
    EXPECT_EQ(run.times_where("hw_fault_actuator"), tick_times(10.0, 15.0));
  }
}

TEST(SimFaultRun, ASaturatedSteeringShowsInTheMeasurementAndTheTrackingError) {
  const FaultRun run = run_fault_config(
      "saturated_steering", with_faults("actuators = [ { start_s = 10.0, duration_s = 5.0, "
                                        "actuator = \"tractor_steering\", mode = "
                                        "\"saturated_max\" } ]"));
  ASSERT_EQ(run.process.exit_code, 0) << run.process.err;
  const std::vector<double> measured = run.column("meas_delta_t");
  const std::vector<double> error = run.column("err_tractor_m");
  // Rate limit 0.5 rad/s: at the 0.61 rad stop within 2 s; the measurement noise is 0.0175.
  for (std::size_t k = 62; k < 75; ++k) EXPECT_NEAR(measured[k], 0.6109, 0.08) << k;
  // Steering hard left on the straight takes the tractor off the path (0.31 m at 10 s, in the
  // standing start's last swing; 0.23 m with the EKF's traction fixed at 1).
  EXPECT_GT(error[74], 1.5);
  EXPECT_LT(error[50], 0.4);
}

TEST(SimFaultRun, ATractionLossShowsInTheTruthAndTheRunCompletes) {
  const FaultRun run = run_fault_config(
      "traction_loss", with_faults("traction_losses = [ { start_s = 10.0, duration_s = 5.0, "
                                   "mu = 0.2, kappa = 0.2, eta = 0.2 } ]"));
  ASSERT_EQ(run.process.exit_code, 0) << run.process.err;
  ASSERT_EQ(run.rows.size(), 101u);
  EXPECT_EQ(unsafe_commands(run), std::vector<std::string>{});
  EXPECT_EQ(run.times_where("hw_fault_traction"), tick_times(10.0, 15.0));
  const std::vector<double> mu = run.column("true_mu");
  for (std::size_t k = 50; k < 75; ++k) EXPECT_EQ(mu[k], 0.2) << k;
}

TEST(SimFaultRun, ReadLatencyBeyondThePeriodShowsAsOverrunsInARealtimeRun) {
  // 1 s at 0.05 s in real time; reads in [0.5, 0.7) s take 80 ms more than the 50 ms period.
  const FaultRun run = run_fault_config(
      "read_latency",
      with_faults("io_latency = [ { start_s = 0.5, duration_s = 0.2, call = \"read\", "
                  "latency_s = 0.08 } ]"),
      {"--set", "run.mode=realtime", "--set", "run.period_s=0.05", "--set", "run.duration_s=1.0"});
  ASSERT_EQ(run.process.exit_code, 0) << run.process.err;
  EXPECT_EQ(unsafe_commands(run), std::vector<std::string>{});
  const std::vector<double> window = tick_times(0.5, 0.7, 0.05);
  EXPECT_EQ(run.times_where("hw_fault_latency"), window);
  const std::vector<double> overran = run.times_where("overrun");
  for (const double t : window) {
    EXPECT_NE(std::find(overran.begin(), overran.end(), t), overran.end()) << t;
  }
  for (const double read_us : run.column("hw_read_us")) EXPECT_TRUE(std::isfinite(read_us));
}

TEST(SimFaultRun, FurrowCheckRefusesABadFaultWithItsPlace) {
  const std::string directory = temporary_directory("check_bad_fault");
  const std::string config = directory + "/bad.toml";
  std::ofstream(config) << with_faults(
      "actuators = [ { start_s = 1.0, duration_s = 1.0, actuator = \"hydrostat\", mode = "
      "\"jammed\" } ]");
  const ProcessResult result = run_furrow({"check", config});
  EXPECT_EQ(result.exit_code, 3) << result.err;
  EXPECT_TRUE(contains(result.err, config + ":11:"));
  EXPECT_TRUE(contains(result.err,
                       "hardware.faults.actuators[0].mode: \"jammed\" is not one of: \"stuck\", "
                       "\"saturated_max\", \"saturated_min\""))
      << result.err;
}

}  // namespace
}  // namespace furrow::testing
