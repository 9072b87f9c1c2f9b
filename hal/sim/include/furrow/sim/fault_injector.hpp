#pragma once
// Applies the configured faults (fault_settings.hpp) to the sim's reads, writes, actuators
// and traction. Sized at construction; every tick-path call is noexcept and allocation-free.

#include <vector>

#include "furrow/model/vehicle_layout.hpp"
#include "furrow/sim/fault_settings.hpp"
#include "furrow/sim/tractor_trailer_plant.hpp"

namespace furrow::sim {

/// Which fault classes are active at one time, for the log's diagnostics.
struct ActiveFaults {
  bool sensor = false;
  bool read_failure = false;
  bool write_failure = false;
  bool latency = false;
  bool actuator = false;
  bool traction = false;
};

class FaultInjector {
 public:
  FaultInjector(FaultSettings settings, const ActuatorSettings& actuators);

  /// Forgets what stuck actuators and frozen channels captured (a fresh run).
  void reset() noexcept;

  bool fails(IoCall call, double time_s) const noexcept;
  /// Sum of the latencies active for `call` at time_s (0 outside every window).
  double latency_s(IoCall call, double time_s) const noexcept;
  ActiveFaults active(double time_s) const noexcept;

  /// Replaces the corrupted channels of `outputs` (a frozen channel repeats what the previous
  /// call delivered) and remembers the result as delivered.
  void corrupt(double time_s, model::OutputVector& outputs) noexcept;
  /// Each coefficient capped by the traction losses active at time_s.
  Traction traction(double time_s, Traction traction) const noexcept;
  /// The targets with faulty actuators' replaced; a stuck actuator captures its position
  /// from `z` when its window opens.
  ActuatorTargets targets(double time_s, const PlantState& z, ActuatorTargets targets) noexcept;
  /// Puts stuck actuators back at their captured positions (after a plant step).
  void hold_stuck(double time_s, PlantState& z) const noexcept;

  const FaultSettings& settings() const noexcept { return settings_; }

 private:
  FaultSettings settings_;
  ActuatorSettings actuators_;
  std::vector<double> stuck_position_;       ///< Per actuator fault.
  std::vector<char> stuck_captured_;         ///< Per actuator fault.
  std::vector<model::OutputVector> frozen_;  ///< Per sensor fault.
  std::vector<char> frozen_captured_;        ///< Per sensor fault.
  model::OutputVector delivered_ = model::OutputVector::Zero();
  bool delivered_any_ = false;
};

}  // namespace furrow::sim
