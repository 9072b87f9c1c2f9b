#pragma once
// The gateway's own safety net: when the core falls silent for longer than the timeout, the
// vehicle is stopped, whatever the core last asked for. Armed by the first valid command.

namespace furrow::emulator {

class CommandWatchdog {
 public:
  explicit CommandWatchdog(double timeout_s) noexcept : timeout_s_(timeout_s) {}

  /// A valid command arrived at `now_s`. Returns true when it ends a timeout (commands resume).
  bool command_received(double now_s) noexcept {
    const bool resumed = timed_out_;
    armed_ = true;
    timed_out_ = false;
    last_command_s_ = now_s;
    return resumed;
  }

  /// True exactly once per silence: at the first check after the timeout elapsed.
  bool expired(double now_s) noexcept {
    if (!armed_ || timed_out_ || now_s - last_command_s_ <= timeout_s_) return false;
    timed_out_ = true;
    return true;
  }

  bool timed_out() const noexcept { return timed_out_; }
  /// Seconds since the last valid command (0 before the first).
  double silence_s(double now_s) const noexcept { return armed_ ? now_s - last_command_s_ : 0.0; }

 private:
  double timeout_s_;
  bool armed_ = false;
  bool timed_out_ = false;
  double last_command_s_ = 0.0;
};

}  // namespace furrow::emulator
