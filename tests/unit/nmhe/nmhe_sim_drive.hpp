#pragma once
// Test-only: drives the simulated vehicle (hal/sim) open loop with a slalom of both steering
// axes at a constant hydrostat, runs the NMHE on its measurements and records estimate and
// truth on every tick.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "furrow/nmhe/nmhe.hpp"
#include "furrow/reference/reference.hpp"
#include "furrow/runtime/parameters.hpp"
#include "furrow/runtime/plugin.hpp"
#include "furrow/sim/simulated_vehicle.hpp"

namespace furrow::nmhe::testing {

/// The vehicle starts at rest at the origin heading east; the sim only uses the first point.
class StartPose final : public reference::Reference {
 public:
  reference::ReferencePoint at(double time_s) const noexcept override {
    reference::ReferencePoint point;
    point.time_s = time_s;
    point.state(model::state::xi) = -2.4;
    return point;
  }
  double duration_s() const noexcept override { return 1000.0; }
};

inline runtime::ParameterSet table(
    std::initializer_list<std::pair<const char*, runtime::ParameterValue>> entries) {
  runtime::ParameterSet set;
  for (const auto& [key, value] : entries) set.set(key, value);
  return set;
}

/// Wet ground from `wet_from_s`: mu, kappa, eta step from 1 to 0.8 / 0.7 / 0.7.
inline runtime::ParameterSet wet_ground_parameters(double wet_from_s) {
  runtime::ParameterSet parameters;
  parameters.set("traction.mode", std::string("steps"));
  parameters.set("traction.steps",
                 std::vector<runtime::ParameterSet>{
                     table({{"start_s", wet_from_s}, {"mu", 0.8}, {"kappa", 0.7}, {"eta", 0.7}})});
  return parameters;
}

/// Slalom: tractor steering +-0.35 rad with an 8 s period, trailer steering +-0.25 rad with
/// a 5 s period (incommensurate, so the two excitations do not stay in phase), HP for 1 m/s.
inline runtime::Command slalom_command(double time_s) {
  runtime::Command command;
  command.input(model::input::delta_t) = 0.35 * std::sin(2.0 * M_PI * time_s / 8.0);
  command.input(model::input::delta_i) = 0.25 * std::sin(2.0 * M_PI * time_s / 5.0 + 1.0);
  command.input(model::input::hp) = 62.5;
  return command;
}

struct DriveRecord {
  double time_s = 0.0;
  runtime::TickStatus status{};
  runtime::Estimate estimate{};
  runtime::TruthSample truth{};
  bool gnss_valid = true;
};

inline runtime::PluginContext drive_context(const reference::Reference& reference,
                                            std::uint64_t seed) {
  runtime::PluginContext context;
  context.instance_name = "hardware";
  context.seed = seed;
  context.reference = &reference;
  context.period_s = 0.2;
  return context;
}

/// Runs `ticks` periods of 0.2 s under command(t); every record is the tick's feedback result.
template <class CommandOfTime>
std::vector<DriveRecord> drive_with(Nmhe& nmhe, const runtime::ParameterSet& sim_parameters,
                                    int ticks, CommandOfTime command_of_time,
                                    std::uint64_t seed = 3) {
  static const StartPose start;
  sim::SimulatedVehicle vehicle;
  const runtime::Status configured = vehicle.configure(sim_parameters, drive_context(start, seed));
  if (!configured) return {};
  if (!vehicle.activate()) return {};
  std::vector<DriveRecord> records;
  records.reserve(ticks);
  runtime::Measurement measurement;
  runtime::Estimate estimate;
  for (int k = 0; k < ticks; ++k) {
    DriveRecord record;
    record.time_s = 0.2 * k;
    (void)vehicle.read(record.time_s, measurement);
    (void)vehicle.truth(record.truth);
    record.gnss_valid = measurement.gnss_valid();
    record.status = nmhe.feedback(measurement, estimate);
    record.estimate = estimate;
    (void)vehicle.write(command_of_time(record.time_s));
    (void)nmhe.prepare();
    records.push_back(record);
  }
  return records;
}

/// drive_with() under the slalom.
inline std::vector<DriveRecord> drive(Nmhe& nmhe, const runtime::ParameterSet& sim_parameters,
                                      int ticks, std::uint64_t seed = 3) {
  return drive_with(nmhe, sim_parameters, ticks, slalom_command, seed);
}

inline bool within_bounds(const runtime::Estimate& e, double drawbar_limit_rad) {
  for (int i = 0; i < 3; ++i) {
    if (!(e.parameters(i) >= 0.0 && e.parameters(i) <= 1.0)) return false;
  }
  return std::abs(e.parameters(model::param::beta)) <= drawbar_limit_rad && e.state.allFinite();
}

/// The larger of the tractor's and the trailer's position error of one estimate (m).
inline double position_error_m(const DriveRecord& r) {
  namespace st = model::state;
  const auto& x = r.estimate.state;
  const auto& t = r.truth.state;
  return std::max(std::hypot(x(st::xt) - t(st::xt), x(st::yt) - t(st::yt)),
                  std::hypot(x(st::xi) - t(st::xi), x(st::yi) - t(st::yi)));
}

/// The worst position_error_m over the records with from_s <= t < to_s.
inline double worst_between(const std::vector<DriveRecord>& records, double from_s, double to_s) {
  double worst = 0.0;
  for (const auto& r : records) {
    if (r.time_s >= from_s - 1e-9 && r.time_s < to_s - 1e-9) {
      worst = std::max(worst, position_error_m(r));
    }
  }
  return worst;
}

}  // namespace furrow::nmhe::testing
