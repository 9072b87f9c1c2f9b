#include "sensor_watchdog.hpp"

#include <algorithm>

namespace furrow::runtime {

namespace {
// Tick times are multiples of the period in floating point: an age that is the timeout up to
// rounding (0.2 * 5 vs 1.0) is not "longer than" it.
constexpr double kRoundingSlack_s = 1e-9;
}  // namespace

bool SensorWatchdog::observe(double now_s, const TickStatus& read_status) noexcept {
  if (read_status.code == TickCode::ok) {
    last_fresh_s_ = now_s;
    age_s_ = 0.0;
    return false;
  }
  ++stale_reads_;
  last_stale_message_ = read_status.message;
  age_s_ = std::max(0.0, now_s - last_fresh_s_);
  longest_age_s_ = std::max(longest_age_s_, age_s_);
  return age_s_ > timeout_s_ + kRoundingSlack_s;
}

}  // namespace furrow::runtime
