#include "furrow/runtime/gnss_outage_metrics.hpp"

#include <cmath>

namespace furrow::runtime {

namespace {

/// The larger of the finite values; NaN when neither is.
double larger(double a, double b) noexcept {
  if (!std::isfinite(a)) return std::isfinite(b) ? b : a;
  return std::isfinite(b) && b > a ? b : a;
}

}  // namespace

std::uint64_t GnssOutageMetrics::unrecovered() const noexcept {
  return count_ - recovered_;
}

void GnssOutageMetrics::observe(double time_s, bool gnss_valid, double err_tractor_m,
                                double err_trailer_m) noexcept {
  if (phase_ == Phase::normal) observe_normal(time_s, gnss_valid);
  if (phase_ == Phase::normal) return;
  const double error_m = larger(err_tractor_m, err_trailer_m);
  max_m_ = larger(max_m_, error_m);
  if (phase_ == Phase::outage) {
    if (!gnss_valid) return;
    phase_ = Phase::recovering;
    returned_s_ = time_s;
    under_since_s_ = kNaN;
  }
  // NaN compares false: a tick without an error has not recovered.
  const bool under = err_tractor_m < settings_.recovered_m && err_trailer_m < settings_.recovered_m;
  observe_recovering(time_s, gnss_valid, under);
}

void GnssOutageMetrics::observe_normal(double time_s, bool gnss_valid) noexcept {
  if (gnss_valid) {
    invalid_since_s_ = kNaN;
    return;
  }
  if (!std::isfinite(invalid_since_s_)) invalid_since_s_ = time_s;
  if (time_s - invalid_since_s_ + 1e-9 < settings_.min_s) return;
  phase_ = Phase::outage;
  ++count_;
}

void GnssOutageMetrics::observe_recovering(double time_s, bool gnss_valid, bool under) noexcept {
  if (!gnss_valid) {  // The fix went again before the loop recovered: the same outage goes on.
    phase_ = Phase::outage;
    return;
  }
  if (!under) {
    under_since_s_ = kNaN;
  } else if (!std::isfinite(under_since_s_)) {
    under_since_s_ = time_s;
  }
  if (std::isfinite(under_since_s_) && time_s - under_since_s_ + 1e-9 >= settings_.hold_s) {
    const double recovery_s = under_since_s_ - returned_s_;
    worst_recovery_s_ = larger(worst_recovery_s_, recovery_s);
    ++recovered_;
    phase_ = Phase::normal;
    invalid_since_s_ = kNaN;
  } else if (time_s - returned_s_ > settings_.allowance_s &&
             !(under_since_s_ - returned_s_ <= settings_.allowance_s)) {
    phase_ = Phase::normal;  // Unrecovered: from here on the tracking figures see it.
    invalid_since_s_ = kNaN;
  }
}

}  // namespace furrow::runtime
