#pragma once
// The "sim" hardware: advances the tractor-trailer plant to each read() time under the last
// written command and returns noisy measurements, with ground truth on the side.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "furrow/runtime/plugin.hpp"
#include "furrow/sim/fault_injector.hpp"
#include "furrow/sim/gnss_schedule.hpp"
#include "furrow/sim/measurement_noise.hpp"
#include "furrow/sim/sim_config.hpp"
#include "furrow/sim/traction_profile.hpp"
#include "furrow/sim/tractor_trailer_plant.hpp"

namespace furrow::sim {

class SimulatedVehicle final : public runtime::Hardware {
 public:
  static runtime::ParameterSchema schema() { return sim_parameter_schema(); }
  /// sim_settings_issues: what configure() refuses in the table.
  static std::vector<runtime::ParameterIssue> validate(const runtime::ParameterSet& parameters,
                                                       const runtime::PluginContext& context) {
    (void)context;
    SimSettings settings;
    return sim_settings_issues(parameters, settings);
  }

  runtime::Status configure(const runtime::ParameterSet& parameters,
                            const runtime::PluginContext& context) override;
  /// Starts a fresh run: the next read() places the vehicle at the reference and the noise
  /// sequence restarts from the seed.
  runtime::Status activate() override;

  std::vector<std::string> diagnostic_names() const override;
  void diagnostics(std::span<double> values) const noexcept override;

  runtime::TickStatus read(double time_s, runtime::Measurement& measurement) noexcept override;
  runtime::TickStatus write(const runtime::Command& command) noexcept override;
  bool truth(runtime::TruthSample& sample) const noexcept override;

  /// The plant's full state (including actual actuator positions) after the last read().
  const PlantState& plant_state() const noexcept { return state_; }
  /// The seed the noise was drawn from.
  std::uint64_t seed() const noexcept { return seed_; }

 private:
  void reset() noexcept;
  void initialise(double time_s) noexcept;
  void advance_to(double time_s) noexcept;
  void record_received(const runtime::Command& command) noexcept;

  std::optional<SimSettings> settings_;
  std::optional<TractorTrailerPlant> plant_;
  std::optional<TractionProfile> traction_profile_;
  std::optional<GnssSchedule> gnss_;
  std::optional<MeasurementNoise> noise_;
  std::optional<FaultInjector> faults_;
  const reference::Reference* reference_ = nullptr;
  std::uint64_t seed_ = 0;

  bool initialised_ = false;
  bool command_written_ = false;
  double time_s_ = 0.0;
  PlantState state_ = PlantState::Zero();
  ActuatorTargets targets_{};
  Traction traction_{};
  bool gnss_dropout_ = false;
  bool gnss_outlier_ = false;
  Eigen::Vector4d last_gnss_fix_m_ = Eigen::Vector4d::Zero();
  std::uint64_t rejected_commands_ = 0;
  ActiveFaults active_faults_{};
  /// The last command write() was handed, whatever became of it, and how many of all those
  /// handed over were non-finite or outside the actuators' ranges.
  runtime::Command received_{};
  bool received_any_ = false;
  std::uint64_t bad_commands_ = 0;
};

}  // namespace furrow::sim
