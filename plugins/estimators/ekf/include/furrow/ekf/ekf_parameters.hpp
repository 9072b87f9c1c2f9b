#pragma once
// The plugin's declared parameters and their translation into EkfOptions.

#include "furrow/ekf/ekf_options.hpp"
#include "furrow/runtime/parameters.hpp"
#include "furrow/runtime/status.hpp"

namespace furrow::ekf {

/// Keys, types, defaults (the paper's sigmas), ranges, units and docs of every parameter.
runtime::ParameterSchema ekf_parameter_schema();

/// Reads every key of the schema from `parameters` (all must be present, as the config loader
/// leaves them) into `options`, with the run's control period, then validates the result.
runtime::Status read_options(const runtime::ParameterSet& parameters, double period_s,
                             EkfOptions& options);

}  // namespace furrow::ekf
