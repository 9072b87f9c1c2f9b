#pragma once
// What the run's events (events.csv, docs/outputs.md) add up to: every non-ok status of a
// plugin hook or of the core's checks on a hook's result, counted by kind (same plugin, phase,
// status and message) for summary.json and the end-of-run report on stderr.

#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

#include "furrow/runtime/status.hpp"

namespace furrow::runtime {

/// One kind of event and how often it happened. Fixed-size, so counting never allocates.
struct EventKind {
  std::array<char, 48> plugin{};    ///< "controller", "estimator", "hardware".
  std::array<char, 16> phase{};     ///< "feedback", "prepare", "read", "write", ...
  std::array<char, 241> message{};  ///< The status's message (truncated to 240 characters).
  TickCode code = TickCode::ok;
  std::uint64_t count = 0;
  double first_time_s = 0.0, last_time_s = 0.0;

  std::string_view plugin_text() const noexcept { return plugin.data(); }
  std::string_view phase_text() const noexcept { return phase.data(); }
  std::string_view message_text() const noexcept { return message.data(); }
};

struct EventSummary {
  /// Kinds counted one by one; the table is sized at setup and never grows on the tick path.
  static constexpr std::size_t kMaxKinds = 32;

  std::string_view file = "events.csv";  ///< Name of the events file beside the log.
  std::uint64_t count = 0;               ///< Every event.
  std::uint64_t degraded = 0;
  std::uint64_t failed = 0;
  std::vector<EventKind> kinds;       ///< In order of first appearance, at most kMaxKinds.
  std::uint64_t uncounted_kinds = 0;  ///< Events of kinds beyond the first kMaxKinds.
};

}  // namespace furrow::runtime
