#pragma once
// The run's reference, built from the validated [reference] table at assembly, so that
// `furrow check` refuses what `furrow run` could not drive: keys the reference type ignores,
// a curve tighter than the tractor can steer, a CSV file that does not load. Each problem is
// a config error at the key it is about (a CSV's own errors also name the CSV's line).

#include <memory>
#include <vector>

#include "furrow/model/vehicle_constants.hpp"
#include "furrow/reference/reference.hpp"
#include "furrow/runtime/config.hpp"
#include "furrow/runtime/envelope_metrics.hpp"
#include "furrow/runtime/run_settings.hpp"

namespace furrow::runtime {

/// Null (with errors appended) when the reference cannot be built.
std::unique_ptr<const reference::Reference> assemble_reference(
    const ConfigDocument& document, const ReferenceSettings& settings,
    const model::VehicleConstants& vehicle, const EnvelopeSettings& steering,
    std::vector<ConfigError>& errors);

}  // namespace furrow::runtime
