#include "status_events.hpp"

#include <algorithm>

#include "fixed_text.hpp"

namespace furrow::runtime {

namespace {

template <std::size_t size>
std::string_view truncated(std::string_view text) noexcept {
  return text.substr(0, size - 1);
}

bool same_kind(const EventKind& kind, std::string_view plugin, std::string_view phase,
               const TickStatus& status) noexcept {
  return kind.code == status.code && kind.plugin_text() == truncated<48>(plugin) &&
         kind.phase_text() == truncated<16>(phase) &&
         kind.message_text() == truncated<241>(status.message);
}

}  // namespace

std::string_view tick_code_name(TickCode code) noexcept {
  switch (code) {
    case TickCode::ok:
      return "ok";
    case TickCode::degraded:
      return "degraded";
    case TickCode::failed:
      return "failed";
  }
  return "unknown";
}

StatusEvents::StatusEvents(EventSummary& summary) : summary_(summary) {
  summary_.kinds.reserve(EventSummary::kMaxKinds);
}

Status StatusEvents::open(const std::filesystem::path& path) {
  return writer_.open(path, {{"t", ColumnKind::real},
                             {"plugin", ColumnKind::text},
                             {"phase", ColumnKind::text},
                             {"status", ColumnKind::text},
                             {"message", ColumnKind::message}});
}

void StatusEvents::count(double time_s, std::string_view plugin, std::string_view phase,
                         const TickStatus& status) noexcept {
  ++summary_.count;
  ++(status.code == TickCode::failed ? summary_.failed : summary_.degraded);
  auto& kinds = summary_.kinds;
  auto found = std::find_if(kinds.begin(), kinds.end(), [&](const EventKind& kind) {
    return same_kind(kind, plugin, phase, status);
  });
  if (found == kinds.end()) {
    if (kinds.size() == EventSummary::kMaxKinds) {
      ++summary_.uncounted_kinds;
      return;
    }
    EventKind& kind = kinds.emplace_back();  // Within the reserved capacity: no allocation.
    copy_truncated(kind.plugin, plugin);
    copy_truncated(kind.phase, phase);
    copy_truncated(kind.message, status.message);
    kind.code = status.code;
    kind.first_time_s = time_s;
    found = kinds.end() - 1;
  }
  ++found->count;
  found->last_time_s = time_s;
}

bool StatusEvents::record(double time_s, std::string_view plugin, std::string_view phase,
                          const TickStatus& status) noexcept {
  if (status.code == TickCode::ok) return true;
  count(time_s, plugin, phase, status);
  writer_.set(0, time_s);
  writer_.set_text(1, plugin);
  writer_.set_text(2, phase);
  writer_.set_text(3, tick_code_name(status.code));
  writer_.set_text(4, status.message);
  return writer_.commit();
}

bool StatusEvents::record_tick(const TickRecord& tick, const EventPlugins& plugins,
                               std::span<const ChainLinkStatus> fallbacks) noexcept {
  const double t = tick.time_s;
  bool written = record(t, plugins.hardware, "read", tick.read_status);
  if (tick.control_ran) {
    const bool estimator_ran = tick.read_status.usable();
    if (estimator_ran) written &= record(t, plugins.estimator, "feedback", tick.est_status);
    if (estimator_ran && tick.est_status.usable()) {
      written &= record(t, plugins.controller, "feedback", tick.ctl_status);
    }
    if (tick.phase_deadline_missed) {
      // Replaced by the fallback, or (phase_deadline_action = "log") only counted.
      const TickStatus late = tick.fell_back && tick.ctl_status.usable()
                                  ? TickStatus::failed("feedback phase past its deadline")
                                  : TickStatus::degraded("feedback phase past its deadline");
      written &= record(t, plugins.controller, "deadline", late);
    }
    for (const ChainLinkStatus& link : fallbacks) {
      written &= record(t, link.instance, "feedback", link.feedback);
    }
    written &= record(t, plugins.controller, "switch", tick.controller_switch);
  }
  written &= record(t, plugins.hardware, "write", tick.write_status);
  if (tick.control_ran) {
    written &= record(t, plugins.estimator, "prepare", tick.est_prepare_status);
    written &= record(t, plugins.controller, "prepare", tick.ctl_prepare_status);
    for (const ChainLinkStatus& link : fallbacks) {
      written &= record(t, link.instance, "prepare", link.prepare);
    }
  }
  written &= record(t, plugins.estimator, "diagnostics", tick.est_diagnostics_status);
  written &= record(t, plugins.controller, "diagnostics", tick.ctl_diagnostics_status);
  written &= record(t, plugins.hardware, "diagnostics", tick.hw_diagnostics_status);
  written &= record(t, plugins.hardware, "truth", tick.truth_status);
  return written;
}

}  // namespace furrow::runtime
