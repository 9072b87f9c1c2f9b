#include "bench_command.hpp"

#include <cmath>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>

#include "furrow/runtime/cli.hpp"
#include "run_command.hpp"

namespace furrow::runtime {

namespace {

struct Column {
  std::string plugin;
  std::string role;  ///< "estimator" or "controller".
  TimeDistribution prepare_us, feedback_us;
  TimeDistribution latency_us;  ///< Sensor to command, of the run that measured the plugin.
  std::string config;
};

/// The paper's Table I (ms), for the plugins that implement the paper's strategies.
const std::map<std::string, std::pair<double, double>>& paper_table() {
  static const std::map<std::string, std::pair<double, double>> table = {
      {"nmhe", {6.0637, 0.7938}}, {"nmpc", {5.1745, 0.2159}}, {"lmpc", {1.2000, 0.0330}}};
  return table;
}

std::string fixed(double value, int digits) {
  std::ostringstream text;
  if (std::isfinite(value)) {
    text << std::fixed << std::setprecision(digits) << value;
  } else {
    text << "-";
  }
  return text.str();
}

}  // namespace

int bench_command(const std::vector<std::string>& configs,
                  const std::vector<std::string>& overrides) {
  std::vector<Column> columns;
  for (const auto& config : configs) {
    RunCommandOptions options;
    options.config_path = config;
    options.output_directory =
        std::filesystem::path("runs") / "bench" / std::filesystem::path(config).stem();
    options.overrides = overrides;
    options.overrides.push_back("run.mode=\"fast\"");
    options.overrides.push_back("run.progress=false");
    options.quiet = true;
    options.force = true;  // The bench's own scratch directory, rewritten on every bench.
    RunRecord record;
    const int code = run_command(options, &record);
    if (code != kExitOk) {
      std::cerr << "furrow bench: " << config << " failed (exit code " << code << ")\n";
      return code;
    }
    const TimeDistribution& latency = record.report.timing.feedback_latency_us;
    auto add = [&](const std::string& plugin, const std::string& role,
                   const TimeDistribution& prepare, const TimeDistribution& feedback) {
      for (const auto& column : columns) {
        if (column.plugin == plugin && column.role == role) return;
      }
      columns.push_back({plugin, role, prepare, feedback, latency, config});
    };
    add(record.identity.estimator_type, "estimator", record.report.timing.est_prepare_us,
        record.report.timing.est_feedback_us);
    add(record.identity.controller_type, "controller", record.report.timing.ctl_prepare_us,
        record.report.timing.ctl_feedback_us);
  }

  constexpr int kLabel = 24;
  constexpr int kCell = 14;
  std::cout << "\nExecution times of the installed strategies (cf. the paper's Table I), in us: "
               "mean over each run, then its percentiles and max (the feedback latency is the "
               "sensor-to-command time of the run that measured the plugin)\n\n";
  std::cout << "  " << std::left << std::setw(kLabel) << "" << std::right;
  for (const auto& column : columns) std::cout << std::setw(kCell) << column.plugin;
  std::cout << "\n";
  auto row = [&](const std::string& label, auto value_of) {
    std::cout << "  " << std::left << std::setw(kLabel) << label << std::right;
    for (const auto& column : columns) std::cout << std::setw(kCell) << value_of(column);
    std::cout << "\n";
  };
  row("Preparation step", [](const Column& c) { return fixed(c.prepare_us.mean(), 1); });
  row("Feedback step", [](const Column& c) { return fixed(c.feedback_us.mean(), 1); });
  row("Overall",
      [](const Column& c) { return fixed(c.prepare_us.mean() + c.feedback_us.mean(), 1); });
  row("Preparation (p50)", [](const Column& c) { return fixed(c.prepare_us.p50(), 1); });
  row("Preparation (p99)", [](const Column& c) { return fixed(c.prepare_us.p99(), 1); });
  row("Preparation (max)", [](const Column& c) { return fixed(c.prepare_us.max(), 1); });
  row("Feedback (p50)", [](const Column& c) { return fixed(c.feedback_us.p50(), 1); });
  row("Feedback (p99)", [](const Column& c) { return fixed(c.feedback_us.p99(), 1); });
  row("Feedback (max)", [](const Column& c) { return fixed(c.feedback_us.max(), 1); });
  row("Feedback latency (p50)", [](const Column& c) { return fixed(c.latency_us.p50(), 1); });
  row("Feedback latency (p99)", [](const Column& c) { return fixed(c.latency_us.p99(), 1); });
  row("Feedback latency (max)", [](const Column& c) { return fixed(c.latency_us.max(), 1); });
  auto paper = [](const Column& c, bool prepare) {
    const auto found = paper_table().find(c.plugin);
    if (found == paper_table().end()) return std::string("");
    return fixed(1000.0 * (prepare ? found->second.first : found->second.second), 1);
  };
  row("Paper: preparation", [&](const Column& c) { return paper(c, true); });
  row("Paper: feedback", [&](const Column& c) { return paper(c, false); });
  std::cout << "\n  (paper: ACADO + qpOASES and LabVIEW on a 2.26 GHz Core2 Quad Q9100)\n";
  for (const auto& column : columns) {
    std::cout << "  " << column.plugin << " (" << column.role << ") measured in " << column.config
              << "\n";
  }
  return kExitOk;
}

}  // namespace furrow::runtime
