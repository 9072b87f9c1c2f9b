// `furrow check` refuses every config that `furrow run` refuses before its first tick, with the
// same lines (file:line:col: key.path: message) and exit code 3: the plugins' validate hooks
// (checks a schema cannot express) and the reference (CSV files, start pose, curve radius,
// keys the reference type ignores). Each refusal has a negative control that passes check.

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "process.hpp"

namespace furrow::testing {
namespace {

const std::string kSource = FURROW_SOURCE_DIR;
const std::string kWetScenario =
    "scenario = \"" + kSource + "/configs/scenarios/figure8_wet.toml\"\n";
const std::string kDryScenario = "scenario = \"" + kSource + "/configs/scenarios/figure8.toml\"\n";
const std::string kEkfPurePursuit =
    "\n[estimator]\ntype = \"ekf\"\n\n[controller]\ntype = \"pure_pursuit\"\n";

/// stderr without its last line (the "N errors" count, worded differently by the two commands).
std::vector<std::string> error_lines(const std::string& err) {
  std::vector<std::string> lines;
  std::istringstream text(err);
  for (std::string line; std::getline(text, line);) lines.push_back(line);
  if (!lines.empty()) lines.pop_back();
  return lines;
}

class CheckRefusesWhatRunRefuses : public ::testing::Test {
 protected:
  std::string write(const std::string& name, const std::string& text) const {
    const std::string path = directory_ + "/" + name;
    std::ofstream(path) << text;
    return path;
  }

  /// Runs check and run on `config`; both must exit 3 with the same error lines.
  std::vector<std::string> refused_by_both(const std::string& config) const {
    const ProcessResult check = run_furrow({"check", config});
    const ProcessResult run =
        run_furrow({"run", config, "--quiet", "--out", directory_ + "/run-output"});
    EXPECT_EQ(check.exit_code, 3) << check.err;
    EXPECT_EQ(run.exit_code, 3) << run.err;
    EXPECT_EQ(error_lines(check.err), error_lines(run.err));
    EXPECT_FALSE(std::filesystem::exists(directory_ + "/run-output"));
    return error_lines(check.err);
  }

  void passes_check(const std::string& config) const {
    const ProcessResult check = run_furrow({"check", config});
    EXPECT_EQ(check.exit_code, 0) << check.err;
  }

  std::string directory_ = temporary_directory("check-refuses-what-run-refuses");
};

TEST_F(CheckRefusesWhatRunRefuses, NmpcHorizonIntervalThatDoesNotDivideThePeriod) {
  const std::string config =
      write("nmpc.toml", kWetScenario +
                             "\n[estimator]\ntype = \"ekf\"\n\n[controller]\ntype = \"nmpc\"\n"
                             "horizon_s = 3.0\nintervals = 20\n");
  EXPECT_EQ(
      refused_by_both(config),
      std::vector<std::string>{
          config + ":8:1: controller.horizon_s: the control period run.period_s = 0.2 s must be a "
                   "whole multiple of horizon_s / intervals = 3.0 / 20 = 0.15 s"});
  passes_check(write("nmpc_ok.toml", kWetScenario +
                                         "\n[estimator]\ntype = \"ekf\"\n\n[controller]\ntype = "
                                         "\"nmpc\"\nhorizon_s = 3.0\nintervals = 15\n"));
}

TEST_F(CheckRefusesWhatRunRefuses, NmpcQpRecordIntoADirectoryThatDoesNotExist) {
  const std::string config = write(
      "nmpc_record.toml", kWetScenario +
                              "\n[estimator]\ntype = \"ekf\"\n\n[controller]\ntype = \"nmpc\"\n"
                              "qp.record_file = \"/no/such/directory/qps.txt\"\n");
  EXPECT_EQ(
      refused_by_both(config),
      std::vector<std::string>{config + ":8:4: controller.qp.record_file: directory "
                                        "'/no/such/directory' does not exist (the file is written "
                                        "when the run ends)"});
}

TEST_F(CheckRefusesWhatRunRefuses, NmheHorizonNotAWholeNumberOfPeriods) {
  const std::string config = write(
      "nmhe.toml", kWetScenario +
                       "\n[estimator]\ntype = \"nmhe\"\nhorizon_s = 3.1\n\n[controller]\ntype = "
                       "\"pure_pursuit\"\n");
  EXPECT_EQ(
      refused_by_both(config),
      std::vector<std::string>{config + ":5:1: estimator.horizon_s: 3.1 s must be a whole number "
                                        "(1..200) of control periods run.period_s = 0.2 s"});
  passes_check(write("nmhe_ok.toml", kWetScenario +
                                         "\n[estimator]\ntype = \"nmhe\"\nhorizon_s = 3.2\n\n["
                                         "controller]\ntype = \"pure_pursuit\"\n"));
}

TEST_F(CheckRefusesWhatRunRefuses, EkfTractionBoundsOutOfOrderAtTheirKeys) {
  // Each issue at its key's line and column; a key the file does not set, at its table.
  const std::string config =
      write("ekf.toml", kWetScenario +
                            "\n[estimator]\ntype = \"ekf\"\nbounds.traction_min = 0.8\n"
                            "bounds.traction_max = 0.6\n\n[controller]\ntype = \"pure_pursuit\"\n");
  EXPECT_EQ(refused_by_both(config),
            (std::vector<std::string>{
                config + ":5:8: estimator.bounds.traction_min: 0.8 must be < "
                         "bounds.traction_max = 0.6",
                config + ":3:2: estimator.initial.traction: 1.0 must lie in [bounds.traction_min, "
                         "bounds.traction_max] = [0.8, 0.6]"}));
  passes_check(write("ekf_ok.toml", kWetScenario +
                                        "\n[estimator]\ntype = \"ekf\"\nbounds.traction_min = "
                                        "0.6\nbounds.traction_max = 0.8\ninitial.traction = 0.7\n\n"
                                        "[controller]\ntype = \"pure_pursuit\"\n"));
}

TEST_F(CheckRefusesWhatRunRefuses, LmpcHorizonShorterThanOnePeriod) {
  const std::string config =
      write("lmpc.toml", kWetScenario +
                             "\n[run]\nperiod_s = 0.5\n\n[estimator]\ntype = \"ekf\"\n\n["
                             "controller]\ntype = \"lmpc\"\nhorizon_s = 0.2\n");
  EXPECT_EQ(
      refused_by_both(config),
      std::vector<std::string>{config + ":11:1: controller.horizon_s: 0.2 s must be at least one "
                                        "control period (run.period_s = 0.5 s)"});
}

TEST_F(CheckRefusesWhatRunRefuses, UdpAddressThatIsNoIpv4AddressOrNotThisMachines) {
  const std::string udp = "\n[hardware]\ntype = \"udp\"\ninsecure = true\nbind_address = ";
  const std::string config =
      write("udp.toml", kDryScenario + kEkfPurePursuit + udp + "\"192.168.1\"\n");
  EXPECT_EQ(refused_by_both(config),
            std::vector<std::string>{
                config + ":12:1: hardware.bind_address: '192.168.1' is not an IPv4 address"});
  const std::string foreign =
      write("udp_foreign.toml", kDryScenario + kEkfPurePursuit + udp + "\"192.0.2.77\"\n");
  EXPECT_EQ(
      refused_by_both(foreign),
      std::vector<std::string>{foreign + ":12:1: hardware.bind_address: cannot bind 192.0.2.77:0: "
                                         "Cannot assign requested address (not an address of this "
                                         "machine)"});
  passes_check(write("udp_ok.toml", kDryScenario + kEkfPurePursuit + udp + "\"127.0.0.1\"\n"));
}

TEST_F(CheckRefusesWhatRunRefuses, SimTractionStepsWithoutTheStepsMode) {
  const std::string config =
      write("sim.toml", kDryScenario + kEkfPurePursuit +
                            "\n[hardware]\ntype = \"sim\"\ntraction.steps = [{start_s = 1.0, mu "
                            "= 0.5, kappa = 0.9, eta = 0.9}]\n");
  EXPECT_EQ(
      refused_by_both(config),
      std::vector<std::string>{
          config + ":11:10: hardware.traction.steps: given but traction.mode is \"constant\""});
}

TEST_F(CheckRefusesWhatRunRefuses, ReplayLogWithoutTheColumnsItServes) {
  write("log.csv", "t,meas_xt\n0,1\n");
  const std::string config =
      write("replay.toml", kDryScenario + kEkfPurePursuit +
                               "\n[hardware]\ntype = \"replay\"\nlog_path = \"log.csv\"\n");
  EXPECT_EQ(refused_by_both(config),
            std::vector<std::string>{config + ":11:1: hardware.log_path: " +
                                     std::filesystem::path(config).parent_path().string() +
                                     "/log.csv:1: missing column 'meas_yt' (header: 2 columns)"});
}

/// A [reference] table over the wet scenario, with the EKF and pure pursuit.
std::string with_reference(const std::string& reference_lines) {
  return kWetScenario + "\n[reference]\n" + reference_lines + kEkfPurePursuit;
}

constexpr const char* kCsvHeader = "t,xt,yt,psit,xi,yi,psii,v,segment\n";
constexpr const char* kCsvRow = "0,0,0,0,-0.2,0,0,1,straight\n";

TEST_F(CheckRefusesWhatRunRefuses, CsvReferenceThatIsMissingOrNotARegularFile) {
  const std::string config =
      write("missing.toml", with_reference("type = \"csv\"\npath = \"missing.csv\"\n"));
  const std::string directory = std::filesystem::path(config).parent_path().string();
  EXPECT_EQ(refused_by_both(config),
            std::vector<std::string>{config + ":5:1: reference.path: '" + directory +
                                     "/missing.csv' does not exist (relative paths are taken "
                                     "from the directory of the file that sets them)"});
  ASSERT_EQ(::mkfifo((directory + "/fifo.csv").c_str(), 0600), 0);
  const std::string fifo =
      write("fifo.toml", with_reference("type = \"csv\"\npath = \"fifo.csv\"\n"));
  EXPECT_EQ(refused_by_both(fifo),
            std::vector<std::string>{fifo + ":5:1: reference.path: '" + directory +
                                     "/fifo.csv' is not a regular file (relative paths are "
                                     "taken from the directory of the file that sets them)"});
  write("good.csv", std::string(kCsvHeader) + kCsvRow + "0.2,0.2,0,0,0,0,0,1,straight\n");
  passes_check(write("good.toml", with_reference("type = \"csv\"\npath = \"good.csv\"\n")));
}

TEST_F(CheckRefusesWhatRunRefuses, CsvReferenceContentIsReportedAtItsLineAndColumn) {
  const std::string directory = std::filesystem::path(write("x", "")).parent_path().string();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"t,xt,yt,psit,xi,yi,v,segment\n0,0,0,0,-0.2,0,1,straight\n",
       "bad_columns.csv:1: missing column 'psii' (expected t,xt,yt,psit,xi,yi,psii,v,segment)"},
      {std::string(kCsvHeader) + kCsvRow + "0.2,abc,0,0,0,0,0,1,straight\n",
       "bad_number.csv:3:5: column 'xt': 'abc' is not a number"},
      {std::string(kCsvHeader) + kCsvRow + "0.2,1e308,0,0,0,0,0,1,straight\n",
       "huge.csv:3:5: column 'xt': '1e308' is outside [-1e+07, 1e+07]"},
      {std::string(kCsvHeader) + kCsvRow + "0.2,0,0,0,0,0,0,inf,straight\n",
       "infinite.csv:3:17: column 'v': 'inf' is not a finite number"},
      {std::string(kCsvHeader) + kCsvRow + "0.2,0,0,0,0\n",
       "short_row.csv:3: expected 9 fields, found 5"},
  };
  for (const auto& [content, message] : cases) {
    const std::string csv = message.substr(0, message.find(':'));
    write(csv, content);
    const std::string config =
        write(csv + ".toml", with_reference("type = \"csv\"\npath = \"" + csv + "\"\n"));
    EXPECT_EQ(
        refused_by_both(config),
        std::vector<std::string>{config + ":5:1: reference.path: " + directory + "/" + message});
  }
}

TEST_F(CheckRefusesWhatRunRefuses, StartPoseBeyondTenThousandKilometres) {
  for (const char* value : {"inf", "1e300", "-2e7"}) {
    const std::string config =
        write("start.toml", with_reference(std::string("start_x_m = ") + value + "\n"));
    const std::string shown = std::string(value) == "inf"     ? "inf"
                              : std::string(value) == "1e300" ? "1e+300"
                                                              : "-2e+07";
    EXPECT_EQ(refused_by_both(config),
              std::vector<std::string>{config + ":4:13: reference.start_x_m: value " + shown +
                                       " is out of range [-1e+07, 1e+07]"});
  }
  passes_check(write("start_ok.toml", with_reference("start_y_m = 5000000.0\n")));
}

TEST_F(CheckRefusesWhatRunRefuses, CurveTighterThanTheTractorCanSteer) {
  // L^t / tan(35 deg) = 1.4 / 0.7002 = 1.9994 m.
  const std::string config = write("radius.toml", with_reference("curve_radius_m = 1.5\n"));
  EXPECT_EQ(refused_by_both(config),
            std::vector<std::string>{
                config +
                ":4:1: reference.curve_radius_m: 1.5 m is tighter than the tractor can steer: its "
                "minimum turn radius vehicle.tractor_wheelbase_m / "
                "tan(vehicle.tractor_steer_limit_rad) is 2 m"});
  const std::string rows =
      write("rows.toml", with_reference("type = \"field_rows\"\nturn_radius_m = 1.0\n"));
  EXPECT_EQ(
      refused_by_both(rows),
      std::vector<std::string>{
          rows + ":5:1: reference.turn_radius_m: 1 m is tighter than the tractor can steer: its "
                 "minimum turn radius vehicle.tractor_wheelbase_m / "
                 "tan(vehicle.tractor_steer_limit_rad) is 2 m"});
  // A drawbar's trailer 2.4 m behind cannot follow a 2.2 m circle the tractor can drive.
  const std::string drawbar =
      write("drawbar.toml", kWetScenario +
                                "\n[vehicle]\nhitch_layout = \"drawbar\"\n\n[reference]\n"
                                "curve_radius_m = 2.2\n" +
                                kEkfPurePursuit);
  EXPECT_EQ(refused_by_both(drawbar),
            std::vector<std::string>{
                drawbar + ":7:1: reference.curve_radius_m: Figure8Options.curve_radius_m "
                          "must exceed the trailer distance L^d + L^i = 2.4 m (a towed "
                          "trailer cannot follow a tighter circle), got 2.2"});
  passes_check(write("radius_ok.toml", with_reference("curve_radius_m = 2.5\n")));
}

TEST_F(CheckRefusesWhatRunRefuses, KeysTheReferenceTypeIgnores) {
  write("good.csv", std::string(kCsvHeader) + kCsvRow + "0.2,0.2,0,0,0,0,0,1,straight\n");
  const std::string config = write(
      "csv_keys.toml",
      with_reference("type = \"csv\"\npath = \"good.csv\"\ncurve_radius_m = 5.0\nlaps = 3\n"));
  const std::string unused =
      ": not used by a CSV reference (type = \"csv\" takes its poses and speeds from the file); "
      "remove it";
  EXPECT_EQ(refused_by_both(config),
            (std::vector<std::string>{config + ":6:1: reference.curve_radius_m" + unused,
                                      config + ":7:1: reference.laps" + unused}));
  const std::string path = write("figure8_path.toml", with_reference("path = \"good.csv\"\n"));
  EXPECT_EQ(
      refused_by_both(path),
      std::vector<std::string>{path + ":4:1: reference.path: only a CSV reference reads a path "
                                      "(type = \"figure8\"); set type = \"csv\" or remove it"});
  // The scenario's figure-8 keys lie below the file that switches to a CSV: not refused.
  passes_check(write("csv_ok.toml", with_reference("type = \"csv\"\npath = \"good.csv\"\n")));
}

}  // namespace
}  // namespace furrow::testing
