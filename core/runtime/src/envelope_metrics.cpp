#include "furrow/runtime/envelope_metrics.hpp"

#include <cmath>

namespace furrow::runtime {

namespace {

double share(std::uint64_t part, std::uint64_t whole) noexcept {
  return whole ? static_cast<double>(part) / static_cast<double>(whole)
               : std::numeric_limits<double>::quiet_NaN();
}

/// Smaller changes of the true traction are not a change (a patch's edge ramps over metres).
constexpr double kTruthChangeTolerance = 1e-6;

bool at_limit(double command_rad, double limit_rad) noexcept {
  return std::abs(command_rad) >= limit_rad - kSteerAtLimitToleranceRad;
}

void add_finite(TrackingError& error, reference::Segment segment, double value) noexcept {
  if (std::isfinite(value)) error.add(segment, value);
}

}  // namespace

double SteeringAtLimit::tractor_share() const noexcept {
  return share(tractor, ticks);
}

double SteeringAtLimit::trailer_share() const noexcept {
  return share(trailer, ticks);
}

void EnvelopeMetrics::observe(const EnvelopeTick& tick) noexcept {
  const bool after_start = tick.time_s >= settings_.settle_s;
  outages_.observe(tick.time_s, tick.gnss_valid, tick.err_tractor_m, tick.err_trailer_m);
  if (after_start && !outages_.excluded()) {
    add_finite(tractor_after_start_, tick.segment, tick.err_tractor_m);
    add_finite(trailer_after_start_, tick.segment, tick.err_trailer_m);
    // NaN compares false: a tick without an error cannot leave the track.
    const bool off =
        tick.err_tractor_m > settings_.left_track_m || tick.err_trailer_m > settings_.left_track_m;
    if (off && !left_track_) {
      left_track_ = true;
      left_track_time_s_ = tick.time_s;
    }
  }
  if (tick.command != nullptr) observe_steering(*tick.command, after_start);
  observe_estimation(tick, after_start);
}

void EnvelopeMetrics::observe_steering(const model::InputVector& command,
                                       bool after_start) noexcept {
  const bool tractor = at_limit(command(model::input::delta_t), settings_.tractor_steer_limit_rad);
  const bool trailer = at_limit(command(model::input::delta_i), settings_.trailer_steer_limit_rad);
  for (SteeringAtLimit* counts : {&steering_, after_start ? &steering_after_start_ : nullptr}) {
    if (counts == nullptr) continue;
    ++counts->ticks;
    if (tractor) ++counts->tractor;
    if (trailer) ++counts->trailer;
  }
}

void EnvelopeMetrics::observe_estimation(const EnvelopeTick& tick, bool after_start) noexcept {
  if (tick.truth == nullptr) return;
  for (const int index : kEstimatedTraction) {
    // The first truth seen is no change (NaN compares unequal, hence the finiteness test).
    if (std::isfinite(last_truth_(index)) &&
        std::abs((*tick.truth)(index)-last_truth_(index)) > kTruthChangeTolerance) {
      truth_changed_s_ = tick.time_s;
    }
  }
  last_truth_ = *tick.truth;
  if (tick.estimated == nullptr) return;
  const bool settled =
      after_start && tick.time_s - truth_changed_s_ >= settings_.estimation_settle_s;
  for (std::size_t i = 0; i < kEstimatedTraction.size(); ++i) {
    const int index = kEstimatedTraction[i];
    const double error = std::abs((*tick.estimated)(index) - (*tick.truth)(index));
    add_finite(estimation_[i], tick.segment, error);
    if (after_start) add_finite(estimation_after_start_[i], tick.segment, error);
    if (settled) add_finite(estimation_settled_[i], tick.segment, error);
  }
}

}  // namespace furrow::runtime
