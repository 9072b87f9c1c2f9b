#pragma once
// The "sim" plugin's parameters: the schema it declares and the typed settings it reads from
// a validated ParameterSet (absent keys take the schema's defaults, so tests may pass a
// partial set). Cross-field rules the schema cannot express are checked here.

#include <cstdint>
#include <optional>
#include <vector>

#include "furrow/runtime/parameters.hpp"
#include "furrow/runtime/plugin.hpp"
#include "furrow/runtime/status.hpp"
#include "furrow/sim/fault_settings.hpp"
#include "furrow/sim/gnss_schedule.hpp"
#include "furrow/sim/measurement_noise.hpp"
#include "furrow/sim/traction_profile.hpp"
#include "furrow/sim/tractor_trailer_plant.hpp"

namespace furrow::sim {

struct SimSettings {
  std::optional<std::uint64_t> seed{};  ///< Overrides the run seed when set.
  double step_s = 0.01;                 ///< RK4 step.
  double initial_offset_lateral_m = 0.0;
  double initial_heading_offset_rad = 0.0;
  double initial_speed_mps = 0.0;
  ActuatorSettings actuators{};
  TractionProfileSettings traction{};
  NoiseSigmas noise{};
  std::vector<TimeWindow> gnss_dropouts{};
  std::vector<OutlierBurst> gnss_outliers{};
  FaultSettings faults{};
};

runtime::ParameterSchema sim_parameter_schema();

/// Fills `settings` from `parameters` (absent keys: their defaults); returns every problem, each
/// naming its key: first the schema's (runtime::parameter_issues: unknown keys, types, ranges,
/// choices, required element keys), then, on a set that passed them, the relations between
/// keys and the fault settings. `settings` is unspecified when there are any.
std::vector<runtime::ParameterIssue> sim_settings_issues(const runtime::ParameterSet& parameters,
                                                         SimSettings& settings);

/// sim_settings_issues as one error ("key: message; key: message").
runtime::Status read_sim_settings(const runtime::ParameterSet& parameters, SimSettings& settings);

}  // namespace furrow::sim
