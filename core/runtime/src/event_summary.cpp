#include "event_summary.hpp"

#include <sstream>

#include "furrow/runtime/run_summary.hpp"
#include "json_text.hpp"
#include "status_events.hpp"

namespace furrow::runtime {

namespace {

std::string kind_json(const EventKind& kind) {
  return "{\"plugin\": " + json_string(std::string(kind.plugin_text())) +
         ", \"phase\": " + json_string(std::string(kind.phase_text())) +
         ", \"status\": " + json_string(std::string(tick_code_name(kind.code))) +
         ", \"message\": " + json_string(std::string(kind.message_text())) +
         ", \"count\": " + std::to_string(kind.count) +
         ", \"first_t_s\": " + json_number(kind.first_time_s) +
         ", \"last_t_s\": " + json_number(kind.last_time_s) + "}";
}

}  // namespace

std::string events_json(const EventSummary& events) {
  std::string kinds;
  for (const EventKind& kind : events.kinds) {
    kinds += (kinds.empty() ? "\n    " : ",\n    ") + kind_json(kind);
  }
  return "{\"file\": " + json_string(std::string(events.file)) +
         ", \"count\": " + std::to_string(events.count) +
         ", \"degraded\": " + std::to_string(events.degraded) +
         ", \"failed\": " + std::to_string(events.failed) +
         ", \"uncounted_kinds\": " + std::to_string(events.uncounted_kinds) +
         ",\n    \"kinds\": [" + kinds + (kinds.empty() ? "]}" : "\n  ]}");
}

void print_event_summary(std::ostream& out, const EventSummary& events) {
  if (events.count == 0) return;
  out << "furrow: " << events.count << (events.count == 1 ? " non-ok status" : " non-ok statuses")
      << " (" << events.failed << " failed, " << events.degraded << " degraded; every one in "
      << events.file << "):\n";
  for (const EventKind& kind : events.kinds) {
    std::ostringstream times;
    times << "t = " << kind.first_time_s;
    if (kind.count > 1) times << " .. " << kind.last_time_s;
    out << "  " << kind.count << " x " << kind.plugin_text() << " " << kind.phase_text() << " "
        << tick_code_name(kind.code) << " (" << times.str() << " s): " << kind.message_text()
        << "\n";
  }
  if (events.uncounted_kinds > 0) {
    out << "  " << events.uncounted_kinds << " more of other kinds (see " << events.file << ")\n";
  }
}

}  // namespace furrow::runtime
