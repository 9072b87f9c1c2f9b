#pragma once
// events.csv: one row per non-ok status (t, plugin, phase, status, message), written as it
// happens with one write(2) per row, and counted by kind into the run's EventSummary. The
// statuses of a finished tick are recorded in phase order; a phase that did not run (no
// measurement, no estimate) records nothing, its cause already did. Never allocates after
// open().

#include <filesystem>
#include <span>
#include <string_view>

#include "furrow/runtime/csv_log_writer.hpp"
#include "furrow/runtime/run_events.hpp"
#include "tick_record.hpp"

namespace furrow::runtime {

/// The instance names events are recorded under.
struct EventPlugins {
  std::string_view hardware = "hardware", estimator = "estimator", controller = "controller";
};

/// "ok", "degraded", "failed".
std::string_view tick_code_name(TickCode code) noexcept;

class StatusEvents {
 public:
  /// Counts into `summary`, which must outlive this object.
  explicit StatusEvents(EventSummary& summary);

  Status open(const std::filesystem::path& path);
  /// Records `status` unless it is ok. Returns false when the events file cannot be written.
  bool record(double time_s, std::string_view plugin, std::string_view phase,
              const TickStatus& status) noexcept;
  /// Every non-ok status of a finished tick: its own, the controller switch, and those of the
  /// fallback controllers (`fallbacks`, recorded under their instance names).
  bool record_tick(const TickRecord& tick, const EventPlugins& plugins,
                   std::span<const ChainLinkStatus> fallbacks = {}) noexcept;

 private:
  void count(double time_s, std::string_view plugin, std::string_view phase,
             const TickStatus& status) noexcept;

  EventSummary& summary_;
  CsvLogWriter writer_;
};

}  // namespace furrow::runtime
