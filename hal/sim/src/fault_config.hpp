#pragma once
// The `faults.*` part of the sim's schema and its reading into FaultSettings. Every rule is a
// schema rule (required keys, ranges, choices), so the config loader reports each bad fault
// with its file:line:col and `furrow check` refuses it.

#include "furrow/runtime/parameters.hpp"
#include "furrow/sim/fault_settings.hpp"
#include "settings_reader.hpp"

namespace furrow::sim {

/// start_s and duration_s, both required, of a window [start_s, start_s + duration_s).
void add_window_specs(runtime::ParameterSchema& schema);

/// faults.sensors, faults.io_failures, faults.io_latency, faults.actuators,
/// faults.traction_losses: arrays of tables, empty by default.
void add_fault_specs(runtime::ParameterSchema& schema);

/// Replaces `faults` with the reader's faults.* values; errors go to the reader.
void read_fault_settings(detail::SettingsReader& reader, FaultSettings& faults);

}  // namespace furrow::sim
