#pragma once
// The faults the sim injects, each in a window [start_s, start_s + duration_s) of run time:
// corrupted measurement channels, failing or slow reads and writes, stuck or saturated
// actuators and traction losses. Read from `[hardware.faults]` (docs/sim.md, "Faults").

#include <cstdint>
#include <vector>

#include "furrow/sim/gnss_schedule.hpp"
#include "furrow/sim/traction_profile.hpp"

namespace furrow::sim {

/// What a corrupted channel reports; its valid flag stays true (the sensor does not know).
enum class SensorFaultMode { nan, inf, frozen };

struct SensorFault {
  TimeWindow window{};
  std::uint32_t channel_mask = 0;  ///< Bit j: output j (model::output order).
  SensorFaultMode mode = SensorFaultMode::nan;
};

/// Which call of the driver an I/O fault hits.
enum class IoCall { read, write };

/// The call fails (TickStatus::failed) while the window lasts.
struct IoFailure {
  TimeWindow window{};
  IoCall call = IoCall::read;
};

/// The call takes `latency_s` longer (wall clock) while the window lasts.
struct IoLatency {
  TimeWindow window{};
  IoCall call = IoCall::read;
  double latency_s = 0.0;
};

enum class ActuatorId { tractor_steering = 0, trailer_steering = 1, hydrostat = 2 };

/// stuck: the actuator holds the position it had when the window opened, whatever is
/// commanded. saturated_max / saturated_min: it runs (lag and rate limit) to that end of its
/// range and stays there.
enum class ActuatorFaultMode { stuck, saturated_max, saturated_min };

struct ActuatorFault {
  TimeWindow window{};
  ActuatorId actuator = ActuatorId::tractor_steering;
  ActuatorFaultMode mode = ActuatorFaultMode::stuck;
};

/// While the window lasts each coefficient is at most the given value.
struct TractionLoss {
  TimeWindow window{};
  Traction ceiling{0.3, 0.3, 0.3};
};

struct FaultSettings {
  std::vector<SensorFault> sensors{};
  std::vector<IoFailure> failures{};
  std::vector<IoLatency> latencies{};
  std::vector<ActuatorFault> actuators{};
  std::vector<TractionLoss> traction_losses{};

  bool empty() const noexcept {
    return sensors.empty() && failures.empty() && latencies.empty() && actuators.empty() &&
           traction_losses.empty();
  }
};

}  // namespace furrow::sim
