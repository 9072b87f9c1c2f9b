#pragma once
// The core's own check of a controller's command before anything is written: every input
// finite and within the actuator ranges (CommandBounds). A command that fails it is treated as
// a failed feedback (the next controller of the chain, or the hold command, is used). The
// refusal's text ("command out of range: delta_t = 1000 outside [-0.611, 0.611] rad") is kept in
// the check's own buffer: no allocation on the tick path.

#include <array>

#include "furrow/runtime/run_settings.hpp"
#include "furrow/runtime/signals.hpp"
#include "furrow/runtime/status.hpp"

namespace furrow::runtime {

class CommandCheck {
 public:
  explicit CommandCheck(const CommandBounds& bounds) noexcept : bounds_(bounds) {}

  /// ok, or failed with "non-finite command" / "command out of range: ...". The message stays
  /// valid until the next call.
  TickStatus check(const Command& command) noexcept;

 private:
  CommandBounds bounds_;
  std::array<char, 128> message_{};
};

}  // namespace furrow::runtime
