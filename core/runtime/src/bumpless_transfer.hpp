#pragma once
// Bumpless switching between the controllers of the chain (and the hold command): on the tick
// the command's source changes, and on every tick after it until the new source's command is
// reached, each steering command moves from the one written before by at most its rate limit
// x period, and the hydrostat rises by at most its rate limit x period. A warm fallback usually
// starts within that step already (it tracks the command the vehicle got); this guarantees it
// for any controller, so a switch never jumps the steering nor lurches the vehicle forward
// (from the hold command's hydrostat 0 to a fallback's 80 %, say). A falling hydrostat passes:
// less drive is the safe side.

#include "furrow/runtime/run_settings.hpp"
#include "furrow/runtime/signals.hpp"

namespace furrow::runtime {

class BumplessTransfer {
 public:
  BumplessTransfer(const CommandBounds& bounds, double period_s) noexcept;

  /// `source`: which link of the chain (or the hold command) computed `command`; `previous`:
  /// the command written the tick before. Limits `command`'s steering and rising hydrostat
  /// during a transfer.
  /// Returns true when it changed `command`.
  bool apply(int source, const Command& previous, Command& command) noexcept;

  bool transferring() const noexcept { return transferring_; }

 private:
  double tractor_step_rad_;
  double trailer_step_rad_;
  double hydrostat_rise_pct_;
  int source_ = 0;  ///< The primary: the run starts on it.
  bool transferring_ = false;
};

}  // namespace furrow::runtime
