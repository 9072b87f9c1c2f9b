#pragma once
// How the loop comes through a loss of GNSS (docs/outputs.md, "gnss_outages"). Without a fix
// the estimators dead-reckon on wheel speed, and a change of traction they cannot see (a wet
// patch) moves the vehicle away from its reference by up to |1 - mu| x speed x outage; no
// controller can prevent that. What the loop owes is to come back once the fix returns. So an
// outage and its recovery are judged on their own figures (how long to get back under
// `recovered_m`), and the after-start tracking figures leave those ticks out. A recovery that
// does not come within `allowance_s` ends the exclusion, so a loop that never recovers still
// shows in the tracking figures and leaves the track. Constant-time and allocation-free.

#include <cstdint>
#include <limits>

namespace furrow::runtime {

struct GnssOutageSettings {
  /// A gap in the fix shorter than this is not an outage (`run.gnss_outage_min_s`).
  double min_s = 1.0;
  /// The longest recovery the loop is allowed after the fix returns
  /// (`run.gnss_recovery_allowance_s`).
  double allowance_s = 15.0;
  /// Both bodies under this error count as recovered (`run.gnss_recovered_m`)...
  double recovered_m = 0.2;
  /// ...once they stay under it this long (`run.gnss_recovery_hold_s`).
  double hold_s = 2.0;
};

class GnssOutageMetrics {
 public:
  explicit GnssOutageMetrics(GnssOutageSettings settings = {}) noexcept : settings_(settings) {}

  /// One tick: whether it had a GNSS fix and both bodies' errors (NaN when unknown).
  void observe(double time_s, bool gnss_valid, double err_tractor_m, double err_trailer_m) noexcept;

  /// True while an outage or its recovery is under way: the tick is judged here, not by the
  /// after-start tracking figures.
  bool excluded() const noexcept { return phase_ != Phase::normal; }

  const GnssOutageSettings& settings() const noexcept { return settings_; }
  std::uint64_t count() const noexcept { return count_; }
  std::uint64_t recovered() const noexcept { return recovered_; }
  /// Outages not recovered within allowance_s (one still under way at the end counts here).
  std::uint64_t unrecovered() const noexcept;
  /// The longest time from a fix's return to the start of its recovery; NaN without one.
  double worst_recovery_s() const noexcept { return worst_recovery_s_; }
  /// The largest error of either body during the outages and their recoveries; NaN without one.
  double max_m() const noexcept { return max_m_; }

 private:
  enum class Phase { normal, outage, recovering };

  void observe_normal(double time_s, bool gnss_valid) noexcept;
  void observe_recovering(double time_s, bool gnss_valid, bool under) noexcept;

  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  GnssOutageSettings settings_;
  Phase phase_ = Phase::normal;
  double invalid_since_s_ = kNaN;
  double returned_s_ = kNaN;
  double under_since_s_ = kNaN;
  std::uint64_t count_ = 0;
  std::uint64_t recovered_ = 0;
  double worst_recovery_s_ = kNaN;
  double max_m_ = kNaN;
};

}  // namespace furrow::runtime
