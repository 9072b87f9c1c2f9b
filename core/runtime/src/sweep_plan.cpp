#include "sweep_plan.hpp"

#include <algorithm>
#include <map>
#include <set>

#include "furrow/runtime/cli.hpp"
#include "furrow/runtime/reference_factory.hpp"
#include "furrow/runtime/run_assembly.hpp"

namespace furrow::runtime {

namespace {

/// One combination of axis values: for each axis, the index of its value.
using Combination = std::vector<std::size_t>;

/// Every combination of `axes` in odometer order (the last axis turns fastest).
std::vector<Combination> cartesian(const std::vector<const SweepAxis*>& axes) {
  std::vector<Combination> all;
  Combination current(axes.size(), 0);
  while (true) {
    all.push_back(current);
    std::size_t k = axes.size();
    while (k > 0) {
      --k;
      if (++current[k] < axes[k]->values.size()) break;
      current[k] = 0;
      if (k == 0) return all;
    }
    if (axes.empty()) return all;
  }
}

std::uint64_t fnv1a(std::uint64_t hash, const std::string& text) {
  for (const unsigned char c : text) hash = (hash ^ c) * 1099511628211ull;
  return (hash ^ 0xff) * 1099511628211ull;  // Separator: "ab"+"c" differs from "a"+"bc".
}

void add_key_columns(const std::vector<SweepAxis>& axes, std::vector<std::string>& columns) {
  for (const SweepAxis& axis : axes) {
    if (std::find(columns.begin(), columns.end(), axis.key) == columns.end()) {
      columns.push_back(axis.key);
    }
  }
}

/// The cells of one scenario, strategy innermost so strategies sit side by side.
void add_scenario_cells(const SweepSpec& spec, const SweepScenario& scenario, SweepPlan& plan) {
  std::vector<const SweepAxis*> axes;
  for (const SweepAxis& axis : scenario.vary) axes.push_back(&axis);
  for (const SweepAxis& axis : spec.vary) axes.push_back(&axis);
  for (const Combination& combination : cartesian(axes)) {
    for (const SweepStrategy& strategy : spec.strategies) {
      SweepCell cell;
      cell.index = plan.cells.size();
      cell.strategy = strategy.name;
      cell.config = strategy.config;
      cell.scenario = scenario.name;
      cell.key_values.assign(plan.key_columns.size(), "");
      cell.overrides = spec.set;
      cell.overrides.insert(cell.overrides.end(), scenario.set.begin(), scenario.set.end());
      for (std::size_t a = 0; a < axes.size(); ++a) {
        const auto column =
            std::find(plan.key_columns.begin(), plan.key_columns.end(), axes[a]->key) -
            plan.key_columns.begin();
        cell.key_values[static_cast<std::size_t>(column)] = axes[a]->labels[combination[a]];
        cell.overrides.push_back(axes[a]->values[combination[a]]);
      }
      plan.cells.push_back(std::move(cell));
    }
  }
}

}  // namespace

SweepPlan plan_sweep(const SweepSpec& spec) {
  SweepPlan plan;
  for (const SweepScenario& scenario : spec.scenarios)
    add_key_columns(scenario.vary, plan.key_columns);
  add_key_columns(spec.vary, plan.key_columns);
  for (const SweepScenario& scenario : spec.scenarios) add_scenario_cells(spec, scenario, plan);
  std::uint64_t hash = 14695981039346656037ull;
  for (const SweepCell& cell : plan.cells) {
    hash = fnv1a(hash, cell.config.string());
    for (const SweepOverride& o : cell.overrides) hash = fnv1a(hash, o.text);
    for (const std::uint64_t seed : spec.seeds) {
      plan.runs.push_back({plan.runs.size(), cell.index, seed});
      hash = fnv1a(hash, std::to_string(seed));
    }
  }
  plan.fingerprint = hash;
  return plan;
}

std::vector<SweepRun> shard_runs(const SweepPlan& plan, std::size_t shard, std::size_t shards) {
  std::vector<SweepRun> runs;
  for (const SweepRun& run : plan.runs) {
    if (run.index % shards == shard - 1) runs.push_back(run);
  }
  return runs;
}

namespace {

/// The lowest longitudinal traction of the simulated ground: the base (where it applies) and
/// every step and patch.
double lowest_traction(const PluginSlot& hardware) {
  if (hardware.type != "sim") return 1.0;
  const ParameterSet& p = hardware.parameters;
  const std::string& mode = p.string("traction.mode");
  double lowest = p.real("traction.mu");
  const auto& steps = p.tables("traction.steps");
  if (mode == "steps" && !steps.empty() && steps.front().real("start_s") <= 0.0) lowest = 1.0;
  for (const ParameterSet& step : steps) lowest = std::min(lowest, step.real("mu"));
  for (const ParameterSet& patch : p.tables("traction.patches")) {
    lowest = std::min(lowest, patch.real("mu"));
  }
  return lowest;
}

/// The fastest the reference drives (sampled every period), m/s; nullopt when it cannot be built.
std::optional<double> fastest_reference_mps(const AssembledRun& run, std::string& error) {
  const auto reference = make_reference(run.reference, run.vehicle, error);
  if (!reference) return std::nullopt;
  double fastest = 0.0;
  const double step_s = run.run.period_s;
  for (double t = 0.0; t <= reference->duration_s(); t += step_s) {
    fastest = std::max(fastest, reference->at(t).state(model::state::v));
  }
  return fastest;
}

/// "<command line>:k:c: ..." names the cell's override k: point at the sweep file instead.
std::string located_in_sweep(const std::string& error, const SweepCell& cell) {
  static const std::string kPrefix = "<command line>:";
  if (error.rfind(kPrefix, 0) != 0) return error;
  const std::size_t number_end = error.find(':', kPrefix.size());
  const std::size_t site_end = error.find(": ", kPrefix.size());
  if (number_end == std::string::npos || site_end == std::string::npos) return error;
  const std::size_t k = std::stoul(error.substr(kPrefix.size(), number_end - kPrefix.size()));
  if (k == 0 || k > cell.overrides.size()) return error;
  const SweepOverride& site = cell.overrides[k - 1];
  return site.where.file + ":" + std::to_string(site.where.line) + ":" +
         std::to_string(site.where.column) + ": " + error.substr(site_end + 2) + " (in '" +
         site.text + "', strategy " + cell.strategy + ")";
}

}  // namespace

SweepCheck check_sweep_cells(SweepPlan& plan) {
  SweepCheck check;
  std::set<std::string> seen;
  for (SweepCell& cell : plan.cells) {
    std::vector<std::string> texts;
    for (const SweepOverride& o : cell.overrides) texts.push_back(o.text);
    const AssemblyResult assembled = assemble_run(cell.config, texts);
    if (!assembled.assembled) {
      for (const std::string& error : assembled.errors) {
        const std::string line = located_in_sweep(error, cell);
        if (seen.insert(line).second) check.errors.push_back(line);
      }
      if (check.exit_code != kExitConfig) check.exit_code = assembled.exit_code;
      continue;
    }
    const AssembledRun& run = *assembled.assembled;
    std::string reference_error;
    const std::optional<double> fastest = fastest_reference_mps(run, reference_error);
    if (!fastest) {
      const std::string line = cell.config.string() + ": reference: " + reference_error +
                               " (scenario " + cell.scenario + ")";
      if (seen.insert(line).second) check.errors.push_back(line);
      check.exit_code = kExitConfig;
      continue;
    }
    const double top_speed_mps =
        lowest_traction(run.hardware) * run.vehicle.hydrostat_gain_mps_per_pct * 100.0;
    cell.reachable = *fastest <= kReachableSpeedShare * top_speed_mps + 1e-9;
  }
  return check;
}

}  // namespace furrow::runtime
