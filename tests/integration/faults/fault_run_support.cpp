#include "fault_run_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace furrow::testing {

namespace {

// The sim's default actuator ranges (docs/sim.md, "Parameters").
constexpr double kTractorSteeringLimitRad = 0.6108652381980153;
constexpr double kTrailerSteeringLimitRad = 0.4363323129985824;
constexpr double kTolerance = 1e-9;

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::stringstream stream(line);
  while (std::getline(stream, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

double number(const std::string& cell) {
  if (cell.empty()) return std::nan("");
  return std::stod(cell);
}

bool within(double value, double minimum, double maximum) {
  return value >= minimum - kTolerance && value <= maximum + kTolerance;
}

}  // namespace

std::vector<double> FaultRun::column(const std::string& name) const {
  std::vector<double> values;
  for (std::size_t j = 0; j < header.size(); ++j) {
    if (header[j] != name) continue;
    for (const auto& row : rows) values.push_back(j < row.size() ? number(row[j]) : std::nan(""));
    return values;
  }
  ADD_FAILURE() << "log.csv has no column " << name;
  return values;
}

std::vector<double> FaultRun::times_where(const std::string& name) const {
  const std::vector<double> t = column("t");
  const std::vector<double> values = column(name);
  std::vector<double> times;
  for (std::size_t k = 0; k < values.size() && k < t.size(); ++k) {
    if (values[k] != 0.0 && !std::isnan(values[k])) times.push_back(t[k]);
  }
  return times;
}

std::string fault_config(const std::string& estimator, const std::string& controller,
                         const std::string& extra, const std::string& estimator_keys) {
  std::ostringstream text;
  text << "scenario = \"" << FURROW_SOURCE_DIR << "/configs/scenarios/figure8_wet.toml\"\n"
       << "[run]\nduration_s = 20.0\n"
       << "[plugins]\nsearch_paths = \"" << FURROW_TEST_PLUGIN_DIR << "\"\n"
       << "[estimator]\ntype = \"" << estimator << "\"\n"
       << estimator_keys << "[controller]\ntype = \"" << controller << "\"\n"
       << extra;
  return text.str();
}

FaultRun run_fault_config(const std::string& name, const std::string& toml,
                          const std::vector<std::string>& options) {
  const std::string directory = temporary_directory(name);
  const std::string config = directory + "/config.toml";
  std::ofstream(config) << toml;
  // A test may run several configs under one name: each run gets an output folder of its own
  // (furrow refuses to write into a non-empty one).
  static int runs = 0;
  const std::string output = directory + "/run" + std::to_string(runs++);
  std::vector<std::string> arguments = {"run", config, "--out", output, "--quiet"};
  arguments.insert(arguments.end(), options.begin(), options.end());

  FaultRun run;
  run.process = run_furrow(arguments);
  std::stringstream log(read_file(output + "/log.csv"));
  std::string line;
  if (std::getline(log, line)) run.header = split(line);
  while (std::getline(log, line)) run.rows.push_back(split(line));
  run.summary = read_file(output + "/summary.json");
  run.output_directory = output;
  return run;
}

std::string everything_written(const FaultRun& run) {
  std::string text = run.process.err;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(run.output_directory, ec)) {
    if (entry.is_regular_file()) text += read_file(entry.path().string());
  }
  return text;
}

std::vector<std::string> unsafe_commands(const FaultRun& run) {
  std::vector<std::string> problems;
  const std::vector<double> t = run.column("t");
  const char* inputs[] = {"delta_t", "delta_i", "hp"};
  const double minimum[] = {-kTractorSteeringLimitRad, -kTrailerSteeringLimitRad, 0.0};
  const double maximum[] = {kTractorSteeringLimitRad, kTrailerSteeringLimitRad, 100.0};
  for (int j = 0; j < 3; ++j) {
    const std::vector<double> sent = run.column(std::string("cmd_") + inputs[j]);
    const std::vector<double> received = run.column(std::string("hw_rx_") + inputs[j]);
    for (std::size_t k = 0; k < sent.size() && k < received.size() && k < t.size(); ++k) {
      const std::string at = "t = " + std::to_string(t[k]) + ": " + inputs[j] + " ";
      if (!within(sent[k], minimum[j], maximum[j])) {
        problems.push_back(at + "cmd " + std::to_string(sent[k]));
      }
      if (!within(received[k], minimum[j], maximum[j])) {
        problems.push_back(at + "received " + std::to_string(received[k]));
      }
      if (received[k] != sent[k] && !(std::isnan(received[k]) && std::isnan(sent[k]))) {
        problems.push_back(at + "received " + std::to_string(received[k]) + " but logged " +
                           std::to_string(sent[k]));
      }
    }
  }
  const std::vector<double> bad = run.column("hw_bad_commands");
  if (bad.empty() || bad.back() != 0.0) {
    problems.push_back("the sim counted " + (bad.empty() ? "?" : std::to_string(bad.back())) +
                       " bad commands");
  }
  return problems;
}

std::vector<double> tick_times(double begin_s, double end_s, double period_s) {
  std::vector<double> times;
  for (int k = 0;; ++k) {
    const double t = k * period_s;
    if (t >= end_s - 1e-9) break;
    if (t >= begin_s - 1e-9) times.push_back(t);
  }
  return times;
}

}  // namespace furrow::testing
