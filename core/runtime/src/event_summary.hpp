#pragma once
// The run's events (non-ok statuses) in summary.json and at the end of the run on stderr
// (docs/outputs.md).

#include <ostream>
#include <string>

#include "furrow/runtime/run_events.hpp"

namespace furrow::runtime {

/// summary.json's "events" object: the file, the counts and each kind with its count.
std::string events_json(const EventSummary& events);

}  // namespace furrow::runtime
