#pragma once
// The plugin's parameters, each declared once (key, range, unit, doc) and bound to its member of
// EkfOptions, whose initialisers are the defaults.

#include <vector>

#include "furrow/ekf/ekf_options.hpp"
#include "furrow/runtime/parameter_binding.hpp"
#include "furrow/runtime/status.hpp"

namespace furrow::ekf {

/// Keys, types, defaults (the paper's sigmas), ranges, units and docs, and where each goes.
const runtime::ParameterBinding<EkfOptions>& ekf_binding();

runtime::ParameterSchema ekf_parameter_schema();

/// Reads `parameters` (absent keys: their defaults) into `options` with the run's control
/// period, and checks the result; every issue names its key. `options` is set only when there
/// are none.
std::vector<runtime::ParameterIssue> read_options(const runtime::ParameterSet& parameters,
                                                  double period_s, EkfOptions& options);

}  // namespace furrow::ekf
