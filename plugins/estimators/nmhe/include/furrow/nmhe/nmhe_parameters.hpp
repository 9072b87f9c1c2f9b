#pragma once
// The plugin's declared parameters and their translation into NmheOptions.

#include <vector>

#include "furrow/nmhe/nmhe_options.hpp"
#include "furrow/runtime/parameters.hpp"
#include "furrow/runtime/status.hpp"

namespace furrow::nmhe {

/// Keys, types, defaults (the paper's values), ranges, units and docs of every parameter.
runtime::ParameterSchema nmhe_parameter_schema();

/// Reads every key of the schema (absent keys take the schema's defaults) with the run's
/// control period and checks the result: the first issue, or none (the plugin's validate).
std::vector<runtime::ParameterIssue> option_issues(const runtime::ParameterSet& parameters,
                                                   double period_s);

/// Reads as option_issues does into `options`; its issue as a Status ("nmhe: key: message").
runtime::Status read_options(const runtime::ParameterSet& parameters, double period_s,
                             NmheOptions& options);

}  // namespace furrow::nmhe
