#pragma once
// Builds the run's reference from the [reference] table.

#include <memory>
#include <string>

#include "furrow/model/vehicle_constants.hpp"
#include "furrow/reference/reference.hpp"
#include "furrow/runtime/run_settings.hpp"

namespace furrow::runtime {

/// Null with `error` set when the reference cannot be built (e.g. a bad CSV file).
std::unique_ptr<reference::Reference> make_reference(const ReferenceSettings& settings,
                                                     const model::VehicleConstants& vehicle,
                                                     std::string& error);

}  // namespace furrow::runtime
