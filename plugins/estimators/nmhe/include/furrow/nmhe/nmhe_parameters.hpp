#pragma once
// The plugin's parameters, each declared once (key, range, unit, doc) and bound to its member of
// NmheOptions, whose initialisers are the defaults (the paper's values).

#include <vector>

#include "furrow/nmhe/nmhe_options.hpp"
#include "furrow/runtime/parameter_binding.hpp"
#include "furrow/runtime/status.hpp"

namespace furrow::nmhe {

const runtime::ParameterBinding<NmheOptions>& nmhe_binding();

runtime::ParameterSchema nmhe_parameter_schema();

/// Reads `parameters` (absent keys: their defaults) into `options` with the run's control
/// period and checks the result; every issue names its key (the plugin's validate). `options`
/// is set only when there are none.
std::vector<runtime::ParameterIssue> read_options(const runtime::ParameterSet& parameters,
                                                  double period_s, NmheOptions& options);

}  // namespace furrow::nmhe
